//! Writes the benchmark report.
//!
//! `bench_report` (the default) writes `benches/results/criterion.md` from the latest
//! criterion results; `bench_report assemble` writes `BENCHMARKS.md` from the files of
//! `benches/results/` (each written by the harness named in [`SECTIONS`]), headings demoted
//! one level, in a fixed order.
//!
//! The criterion report reads every `target/criterion/<group>/<variant>/new/estimates.json` (the median point
//! estimate, in nanoseconds), and writes one table per group with each variant's median and
//! its ratio to the group's typed variant, the goals, the machine, the date and the rustc
//! version, and the build-cost table of `benches/build_cost.sh`
//! (`target/build-cost/build_cost.md`; kept from the previous report when absent).
//!
//! `cargo bench -p ga-benches --features peers && cargo run -p ga-benches --bin bench_report
//! && cargo run -p ga-benches --bin bench_report assemble` (`--criterion DIR`, `--target DIR` and `--out FILE` override the paths; each `--note TEXT`
//! adds a line to the header, e.g. the load average during the run).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{SystemTime, UNIX_EPOCH};

/// One measured variant.
#[derive(Clone, Debug)]
struct Estimate {
    /// Median, ns.
    median: f64,
    /// Lower and upper bounds of the median's confidence interval, ns.
    ci: (f64, f64),
    /// When criterion wrote it (s since the epoch).
    mtime: u64,
}

/// What each group measures, for the report.
fn describe(group: &str) -> &'static str {
    let base = group.trim_end_matches("_f32");
    match base {
        "motor_motor" => "CGA motor ∘ motor (G(4,1,0), null basis). hand: dual-quaternion product (48 mul). clifford: its 16-blade CGA `Motor` (orthonormal e4, e5 basis) `*`. nalgebra: `UnitDualQuaternion * UnitDualQuaternion`, `Isometry3 * Isometry3`.",
        "motor_point" => "CGA motor → conformal point, `M >> X` (typed_euclidean: `down(M >> up(p))`). hand: precomputed rotation matrix + translation (9 mul); hand_dq: quaternion rotation + translation read from the dual quaternion per call. clifford: `Motor.sandwich(RoundPoint)`. nalgebra: `UnitDualQuaternion::transform_point`, `Isometry3 * Point3`.",
        "motor_line" => "CGA motor → dual line (bivector), `M >> L`. hand: Plücker line `(R n, R m + t × R n)` with precomputed R, t. clifford: `Motor.sandwich(Dipole)` (its general bivector).",
        "point_pair" => "Point pair `X ∧ Y` of two conformal points. hand: ten 2×2 determinants. clifford: `RoundPoint.wedge(RoundPoint)`.",
        "line_outer" => "Direct line `X ∧ Y ∧ ei` by outer products (typed and dense: ei is a general `Point` value). hand: the six surviving 2×2 determinants (knows ei is constant). clifford: two wedges.",
        "circle" => "Circle `X ∧ Y ∧ Z`. hand: determinant expansion. clifford: two wedges.",
        "sphere" => "Sphere `W ∧ X ∧ Y ∧ Z`. hand: determinant expansion. clifford: three wedges.",
        "rotor_rotor" => "Rotor ∘ rotor in G(3,0,0). hand: quaternion product (16 mul). clifford: euclidean dim3 `Rotor * Rotor`. nalgebra: `UnitQuaternion * UnitQuaternion`.",
        "pga_motor_motor" => "PGA G(3,0,1) motor ∘ motor (algebra declared in the bench). hand: dual-quaternion product. clifford: its RGA-convention PGA `Motor::compose`. geometric_algebra: `ppga3d::Motor` geometric product (SIMD, f32 only).",
        "pga_motor_point" => "PGA motor → point (trivector), `M >> P`. hand / hand_dq as for CGA. clifford: `Motor.transform(Point)` (antisandwich). geometric_algebra: `Motor.transformation(Point)` (f32 only).",
        "batch_points" => "One motor applied to 1000 points in place. typed_action: `Motor::action()` (rotation matrix + translation) then `apply_all`; typed_sandwich: `down(M >> up(p))` per point; hand: precomputed matrix loop; nalgebra_iso: `Isometry3 * Point3` per point. Times are per 1000 points.",
        _ if group.starts_with("robotics_") => "cga-robotics kinematics and dynamics (`Data` preallocated; every routine except `jacobians_from_fk` includes forward kinematics).",
        _ => "",
    }
}

fn read_estimate(path: &Path) -> Option<Estimate> {
    let text = fs::read_to_string(path).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    let m = &v["median"];
    let mtime = fs::metadata(path)
        .and_then(|m| m.modified())
        .ok()
        .and_then(|t| t.duration_since(UNIX_EPOCH).ok())
        .map_or(0, |d| d.as_secs());
    Some(Estimate {
        median: m["point_estimate"].as_f64()?,
        ci: (
            m["confidence_interval"]["lower_bound"].as_f64()?,
            m["confidence_interval"]["upper_bound"].as_f64()?,
        ),
        mtime,
    })
}

/// Every `<root>/<group>/<variant…>/new/estimates.json`.
fn collect(root: &Path) -> BTreeMap<String, BTreeMap<String, Estimate>> {
    let mut out: BTreeMap<String, BTreeMap<String, Estimate>> = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = fs::read_dir(&dir) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                if p.file_name().is_some_and(|n| n == "report") {
                    continue;
                }
                let est = p.join("new").join("estimates.json");
                if p.file_name().is_some_and(|n| n == "new") {
                    continue;
                }
                if est.is_file() {
                    let rel: Vec<String> = p
                        .strip_prefix(root)
                        .unwrap()
                        .components()
                        .map(|c| c.as_os_str().to_string_lossy().into_owned())
                        .collect();
                    if rel.len() >= 2 {
                        if let Some(x) = read_estimate(&est) {
                            out.entry(rel[0].clone())
                                .or_default()
                                .insert(rel[1..].join("/"), x);
                        }
                    }
                }
                stack.push(p);
            }
        }
    }
    out
}

/// One paired A/B measurement of `products.rs` (`target/criterion/paired.json`).
struct Paired {
    group: String,
    a: String,
    b: String,
    a_ns: f64,
    b_ns: f64,
    ratio: f64,
    q1: f64,
    q3: f64,
}

fn read_paired(path: &Path) -> Vec<Paired> {
    let Ok(text) = fs::read_to_string(path) else {
        return Vec::new();
    };
    let Ok(serde_json::Value::Array(rows)) = serde_json::from_str(&text) else {
        return Vec::new();
    };
    rows.iter()
        .filter_map(|r| {
            Some(Paired {
                group: r["group"].as_str()?.into(),
                a: r["a"].as_str()?.into(),
                b: r["b"].as_str()?.into(),
                a_ns: r["a_ns"].as_f64()?,
                b_ns: r["b_ns"].as_f64()?,
                ratio: r["ratio"].as_f64()?,
                q1: r["ratio_q1"].as_f64()?,
                q3: r["ratio_q3"].as_f64()?,
            })
        })
        .collect()
}

fn fmt_time(ns: f64) -> String {
    if ns < 1e3 {
        format!("{ns:.1} ns")
    } else if ns < 1e6 {
        format!("{:.2} µs", ns / 1e3)
    } else {
        format!("{:.2} ms", ns / 1e6)
    }
}

/// The order of the rows: typed first, then dense, hand, the peers.
fn rank(variant: &str) -> (u8, String) {
    const ROBOTICS: [&str; 11] = [
        "fk",
        "jacobians_from_fk",
        "jacobian",
        "crba",
        "coriolis_matrix",
        "coriolis_qd",
        "gravity",
        "rnea",
        "forward_dynamics",
        "controller_super_twisting",
        "controller_computed_torque",
    ];
    if let Some(i) = ROBOTICS.iter().position(|r| *r == variant) {
        return (10 + i as u8, String::new());
    }
    let r = if variant == "typed" {
        0
    } else if variant.starts_with("typed") {
        1
    } else if variant == "dense" {
        2
    } else if variant.starts_with("hand") {
        3
    } else {
        4
    };
    (r, variant.to_string())
}

fn reference(variants: &BTreeMap<String, Estimate>) -> Option<(&str, f64)> {
    let mut names: Vec<&String> = variants.keys().collect();
    names.sort_by_key(|v| rank(v));
    names
        .into_iter()
        .find(|v| v.starts_with("typed"))
        .map(|v| (v.as_str(), variants[v].median))
}

/// `YYYY-MM-DD HH:MM UTC` of a Unix time (civil-from-days).
fn utc(secs: u64) -> String {
    let days = (secs / 86400) as i64;
    let rem = secs % 86400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02} UTC",
        rem / 3600,
        (rem % 3600) / 60
    )
}

fn command_output(cmd: &str, args: &[&str]) -> String {
    Command::new(cmd)
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into())
}

fn machine() -> String {
    let cpuinfo = fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = cpuinfo
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split(':').nth(1))
        .map_or("unknown CPU".to_string(), |s| s.trim().to_string());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let load = fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|| "unknown".into());
    format!("{model}, {cores} cores (load average when the report was written: {load})")
}

/// The "Build cost" section: the script's latest table, or the one already in `old`.
fn build_cost(target: &Path, old: Option<&str>) -> String {
    if let Ok(t) = fs::read_to_string(target.join("build-cost").join("build_cost.md")) {
        return t.trim_end().to_string();
    }
    if let Some(old) = old {
        if let Some(start) = old.find("## Build cost") {
            let body = &old[start + "## Build cost".len()..];
            let end = body.find("\n## ").unwrap_or(body.len());
            return body[..end].trim().to_string();
        }
    }
    "Not measured yet: run `benches/build_cost.sh` (add `--full` for the whole workspace).".into()
}

fn ratio_words(typed: f64, other: f64) -> String {
    let r = other / typed;
    if (r - 1.0).abs() < 0.005 {
        "same".into()
    } else if r > 1.0 {
        format!("typed {r:.2}× faster")
    } else {
        format!("typed {:.2}× slower", 1.0 / r)
    }
}

/// The sections of `BENCHMARKS.md`, in order: a file of `benches/results/` and the command
/// that writes it.
const SECTIONS: [(&str, &str); 8] = [
    ("peers.md", "`bash benches/peers/run.sh`"),
    (
        "sweep_robust.md",
        "`cga-arm sweep` with the commands the file names",
    ),
    ("robotics_speed.md", "`cargo bench -p ga-benches --bench robotics`"),
    ("macro_f32.md", "`cargo bench -p ga-benches --bench products -- paired`"),
    ("macro_simd.md", "`cargo bench -p ga-benches --bench simd`"),
    ("macro_scaling.md", "`bash benches/macro_scaling.sh`"),
    ("python.md", "`python cga-robotics/python/bench.py`"),
    (
        "criterion.md",
        "`cargo bench -p ga-benches --features peers && cargo run -p ga-benches --bin bench_report`",
    ),
];

/// Writes `out` from the files of `dir` named in [`SECTIONS`] (missing ones are listed as not
/// measured), each file's headings one level down. Returns the number of sections found.
fn assemble(dir: &Path, out: &Path) -> Result<usize, String> {
    let mut md = String::from(
        "# Benchmarks\n\nAssembled by `cargo run -p ga-benches --bin bench_report assemble` from \
         `benches/results/`; each section is written by the command it names, on this project's \
         2-core machine. Only ratios measured in one run (the same process, or alternating \
         processes, on the same inputs) are compared; absolute times vary with the load of the \
         shared machine. Edit the harnesses, not this file.\n\n",
    );
    let mut found = 0;
    for (file, command) in SECTIONS {
        let path = dir.join(file);
        let Ok(text) = fs::read_to_string(&path) else {
            let _ = writeln!(md, "## {file}\n\nNot measured yet: {command}.\n");
            continue;
        };
        found += 1;
        let mut fenced = false;
        // say what wrote the file unless its own header does
        let head: String = text.lines().take(6).collect::<Vec<_>>().join("\n");
        let mut first_heading = !(head.contains("Written by") || head.contains("Generated by"));
        for line in text.lines() {
            if line.trim_start().starts_with("```") {
                fenced = !fenced;
            }
            if !fenced && line.starts_with('#') {
                let _ = writeln!(md, "#{line}");
                if first_heading {
                    first_heading = false;
                    let _ = writeln!(md, "\n(Written by {command}.)");
                }
            } else {
                let _ = writeln!(md, "{line}");
            }
        }
        md.push('\n');
    }
    if found == 0 {
        return Err(format!("no section file in {}", dir.display()));
    }
    fs::write(out, md.trim_end().to_owned() + "\n")
        .map_err(|e| format!("writing {}: {e}", out.display()))?;
    Ok(found)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf();
    let mut target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let mut criterion_dir = None;
    let mut out = root.join("benches").join("results").join("criterion.md");
    let mut notes: Vec<String> = Vec::new();
    while let Some(a) = args.next() {
        match a.as_str() {
            "assemble" => {
                let out = root.join("BENCHMARKS.md");
                match assemble(&root.join("benches").join("results"), &out) {
                    Ok(n) => eprintln!("wrote {} ({n} sections)", out.display()),
                    Err(e) => {
                        eprintln!("bench_report assemble: {e}");
                        std::process::exit(1);
                    }
                }
                return;
            }
            "--criterion" => criterion_dir = args.next().map(PathBuf::from),
            "--out" => out = args.next().map(PathBuf::from).expect("--out FILE"),
            "--target" => target = args.next().map(PathBuf::from).expect("--target DIR"),
            "--note" => notes.push(args.next().expect("--note TEXT")),
            other => {
                eprintln!("unknown argument {other}; usage: bench_report [--criterion DIR] [--target DIR] [--out FILE] [--note TEXT]…");
                std::process::exit(2);
            }
        }
    }
    let criterion_dir = criterion_dir.unwrap_or_else(|| target.join("criterion"));
    let groups = collect(&criterion_dir);
    if groups.is_empty() {
        eprintln!(
            "no criterion results under {}: run `cargo bench -p ga-benches --features peers` first",
            criterion_dir.display()
        );
        std::process::exit(1);
    }
    let old = fs::read_to_string(&out).ok();
    let newest = groups
        .values()
        .flat_map(|g| g.values().map(|e| e.mtime))
        .max()
        .unwrap_or(0);
    let oldest = groups
        .values()
        .flat_map(|g| g.values().map(|e| e.mtime))
        .min()
        .unwrap_or(0);
    let now = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());

    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Criterion: typed products, peers' products, robotics routines\n"
    );
    let _ = writeln!(
        md,
        "Generated by `cargo run -p ga-benches --bin bench_report` from the criterion results of \
         `cargo bench -p ga-benches --features peers` (benches/benches/products.rs, \
         benches/benches/robotics.rs).\n"
    );
    let _ = writeln!(md, "- Machine: {}", machine());
    let _ = writeln!(
        md,
        "- Measured: {} to {}; report written {}",
        utc(oldest),
        utc(newest),
        utc(now)
    );
    let _ = writeln!(
        md,
        "- Compiler: {}",
        command_output("rustc", &["--version"])
    );
    let _ = writeln!(
        md,
        "- Criterion 0.5, median of 30 samples (2 s measurement, 0.5 s warm-up), `bench` profile \
         (opt-level 3, no `-C target-cpu`); inputs random but fixed, passed through `black_box`."
    );
    for n in &notes {
        let _ = writeln!(md, "- {n}");
    }
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "Each table gives the median time of every variant, its 95 % interval, and `typed ÷ this` \
         (the typed variant's time over this one's: below 1 the typed code is faster). Every \
         variant is checked against the others before it is timed (same values after each \
         peer's change of basis).\n"
    );

    // Goals.
    let get = |g: &str, v: &str| groups.get(g).and_then(|g| g.get(v)).map(|e| e.median);
    let paired = read_paired(&criterion_dir.join("paired.json"));
    let pair =
        |g: &str, a: &str, b: &str| paired.iter().find(|p| p.group == g && p.a == a && p.b == b);
    let _ = writeln!(md, "## Goals\n");
    let _ = writeln!(
        md,
        "Two readings of each ratio: the criterion medians of the tables below (measured one \
         after the other), and a paired measurement (`products.rs` alternates 2000-call blocks \
         of the two variants for 401 rounds; median of the per-round ratios and its \
         interquartile range), which cancels most of the drift of a shared, loaded machine. \
         The `/batch` and `/chain` groups alternate 20-call blocks of 256 products (a loop \
         over arrays, and each product waiting for the last; `products/regimes.rs`), times \
         per product.\n"
    );
    let _ = writeln!(md, "| Goal | Criterion medians | Paired ratio | Status |");
    let _ = writeln!(md, "| --- | --- | --- | --- |");
    {
        let crit = match (get("motor_motor", "typed"), get("motor_motor", "hand")) {
            (Some(t), Some(h)) => format!(
                "typed {} / hand {} = {:.2}",
                fmt_time(t),
                fmt_time(h),
                t / h
            ),
            _ => "not measured".into(),
        };
        let (pr, status) = match pair("motor_motor", "typed", "hand") {
            Some(p) => (
                format!("typed/hand = {:.2} (IQR {:.2}–{:.2})", p.ratio, p.q1, p.q3),
                if p.ratio <= 1.2 { "met" } else { "**missed**" },
            ),
            None => ("not measured".into(), "—"),
        };
        let _ = writeln!(
            md,
            "| typed motor∘motor within 1.2× of the hand-written dual-quaternion product | {crit} | {pr} | {status} |"
        );
    }
    {
        let crit = match (get("motor_motor", "typed"), get("motor_motor", "clifford")) {
            (Some(t), Some(c)) => format!(
                "clifford {} / typed {} = {:.1}×",
                fmt_time(c),
                fmt_time(t),
                c / t
            ),
            _ => "not measured (run with `--features peers`)".into(),
        };
        let (pr, status) = match pair("motor_motor", "typed", "clifford") {
            Some(p) => (
                format!(
                    "clifford/typed = {:.1}× (IQR {:.1}–{:.1})",
                    1.0 / p.ratio,
                    1.0 / p.q3,
                    1.0 / p.q1
                ),
                if 1.0 / p.ratio >= 25.0 {
                    "met"
                } else {
                    "**missed**"
                },
            ),
            None => ("not measured".into(), "—"),
        };
        let _ = writeln!(
            md,
            "| typed motor∘motor ≥ 25× faster than clifford's CGA motor | {crit} | {pr} | {status} |"
        );
    }
    if let (Some(t), Some(n)) = (
        get("batch_points", "typed_action"),
        get("batch_points", "nalgebra_iso"),
    ) {
        let pr = pair("batch_points", "typed_action", "nalgebra_iso").map_or("—".into(), |p| {
            format!(
                "typed/nalgebra = {:.2} (IQR {:.2}–{:.2})",
                p.ratio, p.q1, p.q3
            )
        });
        let _ = writeln!(
            md,
            "| (reference) batch motor→1000 points: `action()` + `apply_all` vs nalgebra `Isometry3 * Point3` | typed {} / nalgebra {} = {:.2} | {pr} | {} |",
            fmt_time(t),
            fmt_time(n),
            t / n,
            ratio_words(t, n)
        );
    }
    let _ = writeln!(md);
    if !paired.is_empty() {
        let _ = writeln!(md, "### Paired measurements\n");
        let _ = writeln!(
            md,
            "| Group | A | B | A per call | B per call | A/B median | A/B interquartile range |"
        );
        let _ = writeln!(md, "| --- | --- | --- | ---: | ---: | ---: | ---: |");
        for p in &paired {
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {:.3} | {:.3} – {:.3} |",
                p.group,
                p.a,
                p.b,
                fmt_time(p.a_ns),
                fmt_time(p.b_ns),
                p.ratio,
                p.q1,
                p.q3
            );
        }
        let _ = writeln!(md);
    }

    // Products, then robotics.
    let mut names: Vec<&String> = groups.keys().collect();
    const ORDER: [&str; 18] = [
        "motor_motor",
        "motor_motor_f32",
        "motor_point",
        "motor_point_f32",
        "motor_line",
        "point_pair",
        "line_outer",
        "circle",
        "sphere",
        "rotor_rotor",
        "rotor_rotor_f32",
        "pga_motor_motor",
        "pga_motor_motor_f32",
        "pga_motor_point",
        "pga_motor_point_f32",
        "batch_points",
        "robotics_paper5",
        "robotics_panda7",
    ];
    names.sort_by_key(|g| {
        (
            g.starts_with("robotics_"),
            ORDER.iter().position(|o| o == g).unwrap_or(ORDER.len()),
            g.to_string(),
        )
    });
    let mut heading_robotics = false;
    let _ = writeln!(md, "## Products\n");
    for name in names {
        let variants = &groups[name];
        if name.starts_with("robotics_") && !heading_robotics {
            heading_robotics = true;
            let _ = writeln!(md, "## Robotics\n");
            let _ = writeln!(
                md,
                "Absolute times of cga-robotics' routines alone; the comparison with Pinocchio \
                 and dynibo is the side-by-side harness (`benches/results/peers.md`).\n"
            );
        }
        let stale =
            newest.saturating_sub(variants.values().map(|e| e.mtime).max().unwrap_or(0)) > 86_400;
        let _ = writeln!(
            md,
            "### `{name}`{}\n",
            if stale {
                " (stale: older than the rest by more than a day)"
            } else {
                ""
            }
        );
        let d = describe(name);
        if !d.is_empty() {
            let _ = writeln!(
                md,
                "{d}{}\n",
                if name.ends_with("_f32") { " (f32)" } else { "" }
            );
        }
        let mut rows: Vec<(&String, &Estimate)> = variants.iter().collect();
        rows.sort_by_key(|(v, _)| rank(v));
        let reference = reference(variants);
        let mut header = "| Variant | Median | 95 % interval |".to_string();
        let mut sep = "| --- | ---: | ---: |".to_string();
        if reference.is_some() {
            header.push_str(" typed ÷ this | Reading |");
            sep.push_str(" ---: | --- |");
        }
        let _ = writeln!(md, "{header}\n{sep}");
        for (v, e) in rows {
            let mut row = format!(
                "| {v} | {} | {} – {} |",
                fmt_time(e.median),
                fmt_time(e.ci.0),
                fmt_time(e.ci.1)
            );
            if let Some((rname, t)) = reference {
                if v == rname {
                    row.push_str(" 1 | (reference) |");
                } else {
                    let _ = write!(row, " {:.3} | {} |", t / e.median, ratio_words(t, e.median));
                }
            }
            let _ = writeln!(md, "{row}");
        }
        let _ = writeln!(md);
    }

    let _ = writeln!(md, "## Build cost\n");
    let _ = writeln!(md, "{}\n", build_cost(&target, old.as_deref()));
    let _ = writeln!(
        md,
        "(`benches/build_cost.sh [--full]`: a scratch crate under target/ holding only \
         cga-robotics' conformal `algebra!` declaration, rebuilt after a touch with its \
         dependencies already built; the expansion through `RUSTC_BOOTSTRAP=1 cargo rustc -- \
         -Zunpretty=expanded` and rustfmt; `--full` builds the workspace into a fresh target \
         directory.)"
    );

    fs::write(&out, md).unwrap_or_else(|e| panic!("writing {}: {e}", out.display()));
    eprintln!("wrote {} ({} groups)", out.display(), groups.len());
}
