//! The `cga-arm simulate` and `cga-arm sweep` binaries: output files, the CSV header, the
//! effective configuration repeating the run, and clean failures (exit code 2, the field
//! named, no panic).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use cga_robotics::record::csv_header;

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
        "cga-arm-simulate-{tag}-{}-{nanos}",
        std::process::id()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn assert_clean_failure(o: &Output, needles: &[&str]) {
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
}

fn first_line(p: &Path) -> String {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_owned()
}

#[test]
fn simulate_writes_every_output() {
    let dir = temp_dir("out");
    let out = dir.join("run1");
    let o = run(&[
        "simulate",
        "--duration",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let stdout = text(&o.stdout);
    assert!(stdout.contains("completed"), "{stdout}");
    assert!(stdout.contains("joint limits"), "{stdout}");
    for f in [
        "run.csv",
        "config.toml",
        "summary.txt",
        "summary.json",
        "fig1a_position.png",
        "fig1a_position.svg",
        "fig1b_orientation.png",
        "fig1c_errors.png",
        "torques.png",
        "fig2_snapshots.png",
        "fig2_snapshots.svg",
        "arm.gif",
    ] {
        let p = out.join(f);
        assert!(p.is_file() && p.metadata().unwrap().len() > 0, "{f}");
    }
    assert_eq!(first_line(&out.join("run.csv")), csv_header(5));
    let header = first_line(&out.join("run.csv"));
    assert!(header.starts_with("t,q1,q2,q3,q4,q5,qd1,"));
    assert!(header.ends_with(",e_pos,e_ang,s1,s2,s3,s4,s5,mu1,mu2,mu3,mu4,mu5"));
    let rows = std::fs::read_to_string(out.join("run.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 1 + 1001);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["samples"], 1001);
    assert!(json["stopped"].is_null());

    // The effective configuration repeats the run exactly (another controller too).
    let again = dir.join("run2");
    let cfg = out.join("config.toml");
    let o = run(&[
        "simulate",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
        "--no-figures",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(
        std::fs::read(out.join("run.csv")).unwrap(),
        std::fs::read(again.join("run.csv")).unwrap()
    );
    assert!(!again.join("fig1a_position.png").exists());
    let o = run(&[
        "simulate",
        "--config",
        cfg.to_str().unwrap(),
        "--controller",
        "computed-torque",
        "--duration",
        "0.2",
        "--out",
        again.to_str().unwrap(),
        "--no-figures",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let cfg2 = std::fs::read_to_string(again.join("config.toml")).unwrap();
    assert!(cfg2.contains("controller = \"computed-torque\""), "{cfg2}");
    assert!(cfg2.contains("duration = 0.2"), "{cfg2}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn simulate_bad_configuration_fails_cleanly() {
    let dir = temp_dir("bad");
    let out = dir.join("out");
    let cases: [(&str, &[&str]); 4] = [
        (
            "[super_twisting]\nsigmaa = 80.0\n",
            &["sigmaa", "big_sigma"],
        ),
        (
            "[reference]\ncenter = [0.0, 24.0]\n",
            &["reference.center", "3"],
        ),
        ("plant_step = 0.01\n", &["plant_step"]),
        ("robot = \"puma\"\n", &["puma", "paper-arm"]),
    ];
    for (i, (toml, needles)) in cases.iter().enumerate() {
        let cfg = dir.join(format!("bad{i}.toml"));
        std::fs::write(&cfg, toml).unwrap();
        let o = run(&[
            "simulate",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_clean_failure(&o, needles);
        assert!(o.stdout.is_empty());
    }
    assert_clean_failure(
        &run(&[
            "simulate",
            "--duration",
            "-1",
            "--out",
            out.to_str().unwrap(),
        ]),
        &["duration"],
    );
    assert_clean_failure(
        &run(&[
            "simulate",
            "--config",
            dir.join("missing.toml").to_str().unwrap(),
        ]),
        &["missing.toml"],
    );
    assert_clean_failure(
        &run(&["simulate", "--controller", "pid"]),
        &["pid", "super-twisting"],
    );
    assert!(!out.exists(), "nothing written on failure");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sweep_writes_csv_and_figure() {
    let dir = temp_dir("sweep");
    let o = run(&[
        "sweep",
        "--runs",
        "2",
        "--duration",
        "2.5",
        "--seed",
        "7",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let stdout = text(&o.stdout);
    assert!(stdout.contains("super-twisting") && stdout.contains("computed-torque"));
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 6);
    assert!(lines[0].starts_with("run,controller,mass_scale,inertia_scale,"));
    assert!(lines[0].ends_with(
        ",rms_pos_cm,max_pos_cm,rms_ang_deg,max_ang_deg,peak_tau,tv1,tv2,tv3,tv4,tv5,\
         saturated_time,diverged,stopped"
    ));
    for f in ["sweep.png", "sweep.svg"] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    assert_clean_failure(
        &run(&["sweep", "--duration", "-1", "--out", dir.to_str().unwrap()]),
        &["duration"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_killed_run_s_hidden_folders_are_removed_by_the_next_run() {
    let dir = temp_dir("stale");
    let out = dir.join("run");
    // what a killed `simulate --out run` leaves (no process has a PID that high), one of a
    // running process (this test), and one of another folder
    let stale = [".run.partial-4000000000-17", ".run.old-4000000001-18"];
    let live = format!(".run.partial-{}-19", std::process::id());
    let other = ".runs.partial-4000000000-20";
    for d in stale.iter().copied().chain([live.as_str(), other]) {
        std::fs::create_dir_all(dir.join(d)).unwrap();
        std::fs::write(dir.join(d).join("run.csv"), "t\n").unwrap();
    }
    let o = run(&[
        "simulate",
        "--duration",
        "0.05",
        "--no-figures",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for d in stale {
        assert!(!dir.join(d).exists(), "{d} left behind");
    }
    assert!(
        dir.join(&live).exists(),
        "a running process's folder removed"
    );
    assert!(dir.join(other).exists(), "another folder's partial removed");
    assert!(out.join("run.csv").is_file());
    let left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".run."))
        .collect();
    assert_eq!(left, vec![live.clone()], "only the live partial stays");
}
