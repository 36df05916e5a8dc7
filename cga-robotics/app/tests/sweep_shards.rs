//! `cga-arm sweep --shard K/N` and `cga-arm sweep merge DIR…`: the shards of a sweep, merged,
//! give the single run's `sweep.csv` byte for byte; a missing, repeated or foreign shard is
//! refused, naming it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cga-arm"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn temp_dir(tag: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let d = std::env::temp_dir().join(format!(
        "cga-arm-shards-{tag}-{}-{nanos}",
        std::process::id()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ok(o: &Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "exit {:?}: {err}", o.status.code());
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn clean_failure(o: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
}

fn sweep(out: &Path, extra: &[&str]) -> Output {
    sweep_for(out, "2.1", extra)
}

fn sweep_for(out: &Path, duration: &str, extra: &[&str]) -> Output {
    let mut args = vec![
        "sweep",
        "--runs",
        "6",
        "--duration",
        duration,
        "--seed",
        "7",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run(&args)
}

/// The table of a sweep's output (its lines before the closing "… simulations" line).
fn table(stdout: &str) -> String {
    stdout
        .lines()
        .take_while(|l| !l.contains(" simulations "))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn four_shards_merged_are_the_single_run_byte_for_byte() {
    let dir = temp_dir("merge");
    let single = dir.join("single");
    let whole = ok(&sweep(&single, &[]));
    let shards: Vec<PathBuf> = (1..=4).map(|k| dir.join(format!("shard{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        ok(&sweep(d, &["--shard", &format!("{}/4", k + 1)]));
        let info = std::fs::read_to_string(d.join("shard.json")).unwrap();
        let info: serde_json::Value = serde_json::from_str(&info).unwrap();
        assert_eq!(info["shard"], k + 1);
        assert_eq!(
            (info["of"].as_u64(), info["runs"].as_u64()),
            (Some(4), Some(6))
        );
        // shard k holds the draws i with i mod 4 = k − 1, every controller each
        let rows = cga_arm::sweep::read_sweep_csv(&d.join("sweep.csv")).unwrap();
        let runs: Vec<usize> = (0..6).filter(|i| i % 4 == k).collect();
        let controllers = cga_robotics::scenario::ControllerKind::ALL.len();
        assert_eq!(rows.len(), controllers * runs.len());
        assert!(rows.iter().all(|r| runs.contains(&r.draw.run)));
    }
    let merged = dir.join("merged");
    // the shards in any order
    let mut args = vec!["sweep", "merge"];
    let names: Vec<String> = [2, 0, 3, 1]
        .iter()
        .map(|&i| shards[i].to_str().unwrap().to_string())
        .collect();
    args.extend(names.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    let out = ok(&run(&args));
    let a = std::fs::read(single.join("sweep.csv")).unwrap();
    let b = std::fs::read(merged.join("sweep.csv")).unwrap();
    assert_eq!(
        String::from_utf8_lossy(&a),
        String::from_utf8_lossy(&b),
        "merged sweep.csv differs from the single run's"
    );
    assert_eq!(a, b);
    assert_eq!(table(&out), table(&whole));
    assert!(table(&out).contains("super-twisting"), "{out}");
    for f in ["sweep.png", "sweep.svg"] {
        assert!(merged.join(f).is_file(), "{f}");
    }
    assert!(!merged.join("shard.json").exists());
}

#[test]
fn a_missing_repeated_or_foreign_shard_is_refused() {
    let dir = temp_dir("bad");
    let a = dir.join("a");
    let b = dir.join("b");
    ok(&sweep_for(&a, "0.2", &["--shard", "1/2"]));
    ok(&sweep_for(&b, "0.2", &["--shard", "2/2"]));
    let (a_s, b_s) = (a.to_str().unwrap(), b.to_str().unwrap());
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    clean_failure(
        &run(&["sweep", "merge", a_s, "--out", out_s]),
        &["shard 2/2 not given"],
    );
    clean_failure(
        &run(&["sweep", "merge", a_s, a_s, b_s, "--out", out_s]),
        &["shard 1/2 is both"],
    );
    // a shard of another seed
    let c = dir.join("c");
    ok(&run(&[
        "sweep",
        "--runs",
        "6",
        "--duration",
        "0.2",
        "--seed",
        "8",
        "--shard",
        "2/2",
        "--out",
        c.to_str().unwrap(),
    ]));
    clean_failure(
        &run(&["sweep", "merge", a_s, c.to_str().unwrap(), "--out", out_s]),
        &["not the shards of one sweep", "seed 8"],
    );
    // a folder without sweep.csv
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    clean_failure(
        &run(&["sweep", "merge", empty.to_str().unwrap(), "--out", out_s]),
        &["sweep.csv"],
    );
    assert!(
        !out.join("sweep.csv").exists(),
        "nothing written on failure"
    );
    // bad --shard values
    for bad in ["0/4", "5/4", "x/4", "3"] {
        clean_failure(
            &run(&["sweep", "--shard", bad, "--out", out_s]),
            &["--shard"],
        );
    }
}
