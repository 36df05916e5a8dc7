//! Bad input and faults given to `cga-arm`, as a careless or hostile user would: each case
//! must end quickly with a clear error (exit code 2 and the words that name the problem) or a
//! correct answer, never a hang, a panic, a silent wrong answer or a half-written run.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_cga-arm");

fn temp_dir(tag: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let d = std::env::temp_dir().join(format!("cga-arm-bad-{tag}-{}-{nanos}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs the binary; a run that takes more than `limit` is killed and fails the test (a hang).
fn run_within(args: &[&str], envs: &[(&str, &str)], limit: Duration) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .envs(envs.iter().copied())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let start = Instant::now();
    loop {
        if child.try_wait().expect("wait").is_some() {
            return child.wait_with_output().expect("output");
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let o = child.wait_with_output().expect("output");
            panic!(
                "`cga-arm {}` still running after {limit:?} (a hang); stderr: {}",
                args.join(" "),
                text(&o.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn run(args: &[&str]) -> Output {
    run_within(args, &[], Duration::from_secs(120))
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Exit code `code`, no panic, every needle in standard error.
#[track_caller]
fn assert_fails(o: &Output, code: i32, needles: &[&str]) -> String {
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "exit code; stderr: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
    err
}

/// `simulate --config` with the TOML `toml` into a fresh folder: the output and the folder.
fn simulate_toml(tag: &str, toml: &str, extra: &[&str]) -> (Output, PathBuf) {
    let dir = temp_dir(tag);
    let cfg = dir.join("scenario.toml");
    std::fs::write(&cfg, toml).unwrap();
    let out = dir.join("out");
    let mut args = vec![
        "simulate",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-figures",
    ];
    args.extend_from_slice(extra);
    (run(&args), dir)
}

// ---------------------------------------------------------------------------------------------
// 1. Work bounded up front
// ---------------------------------------------------------------------------------------------

#[test]
fn a_tiny_plant_step_is_refused_at_once_with_the_figure_and_the_limit() {
    let start = Instant::now();
    let (o, dir) = simulate_toml("plant-step", "plant_step = 1e-12\n", &[]);
    assert_fails(
        &o,
        2,
        &[
            "plant_step",
            "1.000e13 plant steps",
            "limit of 1e8",
            "lengthen plant_step",
        ],
    );
    assert!(start.elapsed() < Duration::from_secs(60));
    assert!(!dir.join("out").exists(), "nothing written");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn too_many_samples_or_too_large_a_record_are_refused() {
    let (o, dir) = simulate_toml("samples", "duration = 1e5\n", &[]);
    assert_fails(&o, 2, &["duration", "1.000e8 samples", "limit of 2e6"]);
    let _ = std::fs::remove_dir_all(&dir);
    // a plant step of 1e-300 s: the substep count overflows every integer type
    let (o, dir) = simulate_toml("plant-step-300", "plant_step = 1e-300\n", &[]);
    assert_fails(&o, 2, &["plant_step", "plant steps", "limit of 1e8"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_library_refuses_the_same_work_without_running() {
    use cga_robotics::scenario::{ConfigError, Scenario, ScenarioConfig};
    let start = Instant::now();
    let e = Scenario::new(ScenarioConfig {
        plant_step: 1e-12,
        ..ScenarioConfig::default()
    })
    .unwrap_err();
    assert!(
        matches!(&e, ConfigError::Invalid { field, .. } if field == "plant_step"),
        "{e}"
    );
    assert!(start.elapsed() < Duration::from_secs(30));
}

// ---------------------------------------------------------------------------------------------
// 2. Non-finite results of `eval`
// ---------------------------------------------------------------------------------------------

fn eval_states(tag: &str, json: &str, extra: &[&str]) -> Output {
    let dir = temp_dir(tag);
    let states = dir.join("states.json");
    std::fs::write(&states, json).unwrap();
    let mut args = vec!["eval", "--paper-arm", "--states", states.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = run(&args);
    let _ = std::fs::remove_dir_all(&dir);
    o
}

#[test]
fn eval_with_huge_rates_is_an_error_naming_the_state_and_the_quantity() {
    let o = eval_states(
        "qd",
        r#"[{"q": [0.1, 0.2, 0.3, 0.4, 0.5]},
            {"q": [0.1, 0.2, 0.3, 0.4, 0.5], "qd": [1e160, 0, 0, 0, 0]}]"#,
        &[],
    );
    assert_fails(
        &o,
        2,
        &[
            "state 1",
            "coriolis_times_qd",
            "not a finite number",
            "|qd| 1e160",
        ],
    );
    assert!(
        o.stdout.is_empty(),
        "no JSON with nulls: {}",
        text(&o.stdout)
    );
}

#[test]
fn eval_with_huge_gravity_is_an_error_not_null() {
    let o = eval_states(
        "gravity",
        r#"[{"q": [0.1, 0.2, 0.3, 0.4, 0.5]}]"#,
        &["--gravity", "0,0,1e308"],
    );
    assert_fails(
        &o,
        2,
        &["state 0", "not a finite number", "|gravity| 1e308"],
    );
    assert!(!text(&o.stdout).contains("null"));
}

#[test]
fn eval_of_a_finite_state_still_prints_numbers_only() {
    let o = eval_states(
        "ok",
        r#"[{"q": [0.1, 0.2, 0.3, 0.4, 0.5], "qd": [1e3, -1e3, 0, 0, 0]}]"#,
        &[],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(
        out.contains("forward_dynamics_qdd") && !out.contains("null"),
        "{out}"
    );
}

#[test]
fn eval_of_a_massless_chain_gives_its_kinematics_and_says_why_no_forward_dynamics() {
    let dir = temp_dir("massless");
    let urdf = dir.join("massless.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="massless">
  <link name="base"/><link name="a"/><link name="b"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="1 0 0"/><axis xyz="0 1 0"/></joint>
</robot>"#,
    )
    .unwrap();
    let states = dir.join("states.json");
    std::fs::write(&states, r#"[{"q": [0.0, 0.0]}, {"q": [0.5, 0.1]}]"#).unwrap();
    let o = run(&[
        "eval",
        "--urdf",
        urdf.to_str().unwrap(),
        "--tool",
        "b",
        "--states",
        states.to_str().unwrap(),
    ]);
    let _ = std::fs::remove_dir_all(&dir);
    // exit 3: printed, but incomplete; the message names the states and the cause
    assert_fails(
        &o,
        3,
        &["2 state(s) without forward dynamics", "state 0", "singular"],
    );
    let out: serde_json::Value = serde_json::from_slice(&o.stdout).expect("the JSON is printed");
    let s0 = &out["states"][0];
    assert_eq!(s0["tool_position"], serde_json::json!([1.0, 0.0, 0.0]));
    assert!(s0.get("forward_dynamics_qdd").is_none(), "{s0}");
    assert!(s0["dynamics_error"].as_str().unwrap().contains("singular"));
    assert!(!text(&o.stdout).contains("null"));
}

// ---------------------------------------------------------------------------------------------
// 3. The duration is a whole number of control periods
// ---------------------------------------------------------------------------------------------

#[test]
fn a_duration_shorter_than_one_control_period_is_refused() {
    let (o, dir) = simulate_toml(
        "period",
        "control_period = 2.0\nplant_step = 1.0\nduration = 0.5\n",
        &[],
    );
    assert_fails(
        &o,
        2,
        &["duration", "0.5 s is shorter than one control period (2 s)"],
    );
    let _ = std::fs::remove_dir_all(&dir);
    let dir = temp_dir("tiny-duration");
    let out = dir.join("out");
    let o = run(&[
        "simulate",
        "--duration",
        "1e-9",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_fails(&o, 2, &["duration", "shorter than one control period"]);
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_duration_between_whole_periods_is_refused_with_both_neighbours() {
    let (o, dir) = simulate_toml("fraction", "duration = 0.0105\n", &[]);
    assert_fails(
        &o,
        2,
        &[
            "not a whole number of control periods",
            "10.5 periods",
            "0.01 s",
            "0.011 s",
        ],
    );
    let _ = std::fs::remove_dir_all(&dir);
    let o = run(&["sweep", "--runs", "1", "--duration", "2.0005"]);
    assert_fails(&o, 2, &["duration", "not a whole number"]);
}

#[test]
fn the_header_and_summary_state_the_duration_that_ran() {
    let (o, dir) = simulate_toml(
        "real-duration",
        "control_period = 0.02\nplant_step = 0.005\nduration = 0.1\n",
        &[],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let stdout = text(&o.stdout);
    assert!(stdout.contains("0.1 s at 50 Hz"), "{stdout}");
    let rows = std::fs::read_to_string(dir.join("out/run.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 1 + 6, "t = 0, 0.02, …, 0.1");
    let cfg = std::fs::read_to_string(dir.join("out/config.toml")).unwrap();
    assert!(cfg.contains("0.1 s at 50 Hz"), "{cfg}");
    let _ = std::fs::remove_dir_all(&dir);
}

// ---------------------------------------------------------------------------------------------
// 6. An unreachable target names the target and the reach
// ---------------------------------------------------------------------------------------------

#[test]
fn an_unreachable_reference_names_the_target_and_the_reach() {
    let (o, dir) = simulate_toml("reach", "[reference]\ncenter = [1000.0, 0.0, 0.0]\n", &[]);
    let err = assert_fails(
        &o,
        2,
        &[
            "reference.center",
            "(1007.0000, 0.0000, 0.0000) cm",
            "beyond the arm's reach",
        ],
    );
    assert!(!err.contains("initial.ik_seed"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_reach_bounds_every_pose_of_the_arm() {
    use cga_robotics::model::Model;
    use cga_robotics::scenario::arm_reach;
    let model = Model::paper_arm();
    let reach = arm_reach(&model);
    let o = model.joint_origins()[0];
    let base = nalgebra::Vector3::new(o.e1, o.e2, o.e3);
    let mut data = model.data();
    let mut farthest: f64 = 0.0;
    for k in 0..500 {
        let q: Vec<f64> = (0..model.nq())
            .map(|j| ((k * 7 + j * 13) % 97) as f64 / 97.0 * std::f64::consts::TAU - 3.1)
            .collect();
        cga_robotics::forward_kinematics::forward_kinematics(&model, &mut data, &q);
        farthest = farthest.max((data.tool_position() - base).norm());
    }
    assert!(farthest <= reach * (1.0 + 1e-12), "{farthest} > {reach}");
    assert!(
        farthest > 0.5 * reach,
        "the bound is not vacuous: {farthest} vs {reach}"
    );
}

// ---------------------------------------------------------------------------------------------
// 9. Atomic output; a diverged run exits non-zero
// ---------------------------------------------------------------------------------------------

#[test]
fn a_diverged_run_exits_3_with_its_record_marked_stopped() {
    let (o, dir) = simulate_toml("diverged", "[divergence]\nmax_joint_rate = 1e-3\n", &[]);
    assert_fails(&o, 3, &["stopped early", "max_joint_rate", "stopped.txt"]);
    let out = dir.join("out");
    let stopped = std::fs::read_to_string(out.join("stopped.txt")).unwrap();
    assert!(stopped.contains("stopped early"), "{stopped}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(
        json["stopped"].as_str().unwrap().contains("diverged"),
        "{json}"
    );
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    assert!(summary.contains("diverged"), "{summary}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_folder_that_is_not_a_run_is_left_alone() {
    let dir = temp_dir("foreign");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = run(&[
        "simulate",
        "--duration",
        "0.01",
        "--out",
        out.to_str().unwrap(),
        "--no-figures",
    ]);
    assert_fails(&o, 2, &["is not a `cga-arm simulate` run", "notes.txt"]);
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    assert!(!out.join("run.csv").exists());
    // a file in the way
    let file = dir.join("file");
    std::fs::write(&file, "x").unwrap();
    let o = run(&[
        "simulate",
        "--duration",
        "0.01",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_fails(&o, 2, &["not a folder"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The files of a run folder, name → content (`None` if there is no folder).
fn snapshot(dir: &Path) -> Option<Vec<(String, Vec<u8>)>> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .ok()?
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    Some(v)
}

/// Whether `dir` holds a complete run of `seconds` at 1 kHz: every file, and a CSV of
/// `1 + 1000 · seconds` rows.
fn is_complete_run(dir: &Path, seconds: f64) -> bool {
    let csv = std::fs::read_to_string(dir.join("run.csv")).unwrap_or_default();
    ["config.toml", "summary.txt", "summary.json"]
        .iter()
        .all(|f| dir.join(f).is_file())
        && csv.lines().count() == 2 + (seconds * 1000.0).round() as usize
}

#[test]
fn a_new_run_replaces_the_old_one_whole() {
    let dir = temp_dir("replace");
    let out = dir.join("out");
    let sim = |d: &str, figures: bool| {
        let mut a = vec!["simulate", "--duration", d, "--out", out.to_str().unwrap()];
        if !figures {
            a.push("--no-figures");
        }
        run(&a)
    };
    assert!(sim("0.3", true).status.success());
    assert!(out.join("arm.gif").is_file());
    std::fs::write(out.join("sweep.csv"), "kept").unwrap();
    let o = sim("0.2", false);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(is_complete_run(&out, 0.2));
    assert!(!out.join("arm.gif").exists(), "no figure of the old run");
    assert_eq!(
        std::fs::read_to_string(out.join("sweep.csv")).unwrap(),
        "kept"
    );
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n != "out")
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_killed_run_leaves_the_old_run_or_nothing_never_a_partial_one() {
    let dir = temp_dir("kill");
    let out = dir.join("out");
    let old_run = || {
        let o = run(&[
            "simulate",
            "--duration",
            "0.1",
            "--out",
            out.to_str().unwrap(),
            "--no-figures",
        ]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        snapshot(&out).unwrap()
    };
    let mut old = old_run();
    let fresh = dir.join("fresh");
    for (i, delay_ms) in [30_u64, 150, 400, 900, 1800, 3000].into_iter().enumerate() {
        for (target, had_run) in [(&out, true), (&fresh, false)] {
            let mut child = Command::new(BIN)
                .args(["simulate", "--duration", "2", "--out"])
                .arg(target)
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .unwrap();
            std::thread::sleep(Duration::from_millis(delay_ms));
            let _ = child.kill();
            let status = child.wait().unwrap();
            let finished = status.success();
            if had_run {
                let now = snapshot(target);
                assert!(
                    now.is_none()
                        || now.as_ref() == Some(&old)
                        || (finished && is_complete_run(target, 2.0)),
                    "kill {i} after {delay_ms} ms: `out` is neither the old run nor a new \
                     complete one"
                );
                if now.as_ref() != Some(&old) {
                    // absent (killed between the two renames) or replaced: start again
                    let _ = std::fs::remove_dir_all(target);
                    old = old_run();
                }
            } else if target.exists() {
                assert!(
                    is_complete_run(target, 2.0),
                    "kill {i} after {delay_ms} ms: a partial run at the target"
                );
                std::fs::remove_dir_all(target).unwrap();
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

// ---------------------------------------------------------------------------------------------
// 10. The sweep's progress off a terminal
// ---------------------------------------------------------------------------------------------

#[test]
fn sweep_prints_progress_lines_when_stderr_is_not_a_terminal() {
    let dir = temp_dir("sweep-progress");
    let o = run_within(
        &[
            "sweep",
            "--runs",
            "2",
            "--duration",
            "0.2",
            "--out",
            dir.to_str().unwrap(),
        ],
        &[("CGA_ARM_PROGRESS_SECONDS", "0")],
        Duration::from_secs(120),
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let err = text(&o.stderr);
    assert!(
        err.contains("sweep: 2 draws × 3 controllers of 0.2 s each"),
        "{err}"
    );
    for k in 1..=6 {
        assert!(err.contains(&format!("sweep: {k}/6 simulations")), "{err}");
    }
    let rows = cga_arm::sweep::read_sweep_csv(&dir.join("sweep.csv")).unwrap();
    assert_eq!(rows.len(), 6);
    let _ = std::fs::remove_dir_all(&dir);
}
