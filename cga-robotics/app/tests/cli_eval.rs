//! The `cga-arm eval` binary: its output against the Pinocchio reference, option parsing
//! (negative gravity values) and error handling (exit code 2, a helpful message, no panic).

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

fn data(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data")
        .join(file)
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cga-arm"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn assert_clean_failure(o: &Output, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    assert!(o.stdout.is_empty(), "no output on failure");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
}

fn flatten(v: &Value, out: &mut Vec<f64>) {
    match v {
        Value::Number(x) => out.push(x.as_f64().unwrap()),
        Value::Array(a) => a.iter().for_each(|x| flatten(x, out)),
        Value::Object(o) => {
            for key in ["point", "direction"] {
                flatten(&o[key], out);
            }
        }
        other => panic!("unexpected {other}"),
    }
}

fn temp_file(name: &str, contents: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cga-arm-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, contents).unwrap();
    p
}

const FIELDS: [&str; 13] = [
    "tool_position",
    "tool_z_axis",
    "joint_axes",
    "link_com",
    "jacobian_position",
    "jacobian_angular",
    "jacobian_z_axis",
    "mass_matrix",
    "coriolis_matrix",
    "coriolis_times_qd",
    "gravity",
    "inverse_dynamics_tau",
    "forward_dynamics_qdd",
];

fn compare_with_reference(out: &Output) {
    assert!(out.status.success(), "stderr: {}", stderr(out));
    let ours: Value = serde_json::from_slice(&out.stdout).expect("stdout is JSON");
    let text = std::fs::read_to_string(data("paper_arm.json")).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let (ours, refs) = (
        ours["states"].as_array().unwrap(),
        reference["states"].as_array().unwrap(),
    );
    assert_eq!(ours.len(), refs.len());
    for field in FIELDS {
        let mut worst = 0.0_f64;
        for (o, r) in ours.iter().zip(refs) {
            let (mut a, mut b) = (Vec::new(), Vec::new());
            flatten(&o[field], &mut a);
            flatten(&r[field], &mut b);
            assert_eq!(a.len(), b.len(), "{field}");
            let scale = b.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            let err = a
                .iter()
                .zip(&b)
                .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
            worst = worst.max(if scale > 0.0 { err / scale } else { err });
        }
        eprintln!("  {field:<22} {worst:.3e}");
        assert!(worst <= 1e-9, "{field}: {worst:e}");
    }
}

#[test]
fn eval_paper_arm_urdf_matches_pinocchio() {
    let urdf = data("paper_arm.urdf");
    let states = data("paper_arm.json");
    let out = run(&[
        "eval",
        "--urdf",
        urdf.to_str().unwrap(),
        "--tool",
        "tool",
        "--gravity",
        "0,-9.81,0",
        "--states",
        states.to_str().unwrap(),
    ]);
    compare_with_reference(&out);
}

#[test]
fn eval_built_in_paper_arm_matches_pinocchio() {
    // the built-in arm's default gravity is the paper's (0, −9.81, 0)
    let states = data("paper_arm.json");
    let out = run(&["eval", "--paper-arm", "--states", states.to_str().unwrap()]);
    compare_with_reference(&out);
    // a plain list of states works too, and `--gravity=` with a negative first value
    let text = std::fs::read_to_string(&states).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    let list: Vec<Value> = v["states"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            serde_json::json!({"q": s["q"], "qd": s["qd"], "qdd": s["qdd"], "tau_in": s["tau_in"]})
        })
        .collect();
    let p = temp_file("list.json", &serde_json::to_string(&list).unwrap());
    let out = run(&[
        "eval",
        "--paper-arm",
        "--gravity=0,-9.81,0",
        "--states",
        p.to_str().unwrap(),
    ]);
    compare_with_reference(&out);
}

#[test]
fn negative_gravity_values_parse() {
    let p = temp_file("one.json", r#"[{"q": [0.1, 0.2, 0.3, 0.4, 0.5]}]"#);
    for g in ["0,-9.81,0", "-1,0,0", "-9.81,-0,-0.0"] {
        let out = run(&[
            "eval",
            "--paper-arm",
            "--gravity",
            g,
            "--states",
            p.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "--gravity {g}: {}", stderr(&out));
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["states"].as_array().unwrap().len(), 1);
    }
    // gravity along −x: the torques differ from those with gravity along −y
    let torques = |g: &str| -> Vec<f64> {
        let out = run(&[
            "eval",
            "--paper-arm",
            "--gravity",
            g,
            "--states",
            p.to_str().unwrap(),
        ]);
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        serde_json::from_value(v["states"][0]["gravity"].clone()).unwrap()
    };
    let (gx, gy) = (torques("-1,0,0"), torques("0,-1,0"));
    assert!(gx.iter().zip(&gy).any(|(a, b)| (a - b).abs() > 1e-6));
    // and a zero gravity gives zero torques
    assert!(torques("0,0,0").iter().all(|t| *t == 0.0));
}

#[test]
fn missing_states_file_is_a_clean_error() {
    let out = run(&[
        "eval",
        "--paper-arm",
        "--states",
        "/nonexistent/states.json",
    ]);
    assert_clean_failure(&out, &["/nonexistent/states.json", "cannot read"]);
}

#[test]
fn missing_urdf_file_is_a_clean_error() {
    let p = temp_file("s.json", r#"[{"q": [0, 0, 0, 0, 0]}]"#);
    let out = run(&[
        "eval",
        "--urdf",
        "/nonexistent/robot.urdf",
        "--tool",
        "tool",
        "--states",
        p.to_str().unwrap(),
    ]);
    assert_clean_failure(&out, &["/nonexistent/robot.urdf"]);
}

#[test]
fn unknown_tool_link_is_a_clean_error() {
    let p = temp_file("s2.json", r#"[{"q": [0, 0, 0, 0, 0]}]"#);
    let urdf = data("paper_arm.urdf");
    let out = run(&[
        "eval",
        "--urdf",
        urdf.to_str().unwrap(),
        "--tool",
        "no_such_link",
        "--states",
        p.to_str().unwrap(),
    ]);
    assert_clean_failure(&out, &["no_such_link"]);
}

#[test]
fn bad_json_is_a_clean_error() {
    let p = temp_file("bad.json", "[{\"q\": [0, 0, 0, 0, 0]},\n {\"q\": [1, 2,]}]");
    let out = run(&["eval", "--paper-arm", "--states", p.to_str().unwrap()]);
    assert_clean_failure(&out, &["bad.json", "invalid JSON", "line 2"]);

    let p = temp_file("notalist.json", r#"{"q": [0, 0, 0, 0, 0]}"#);
    let out = run(&["eval", "--paper-arm", "--states", p.to_str().unwrap()]);
    assert_clean_failure(&out, &["notalist.json", "states"]);

    let p = temp_file(
        "noq.json",
        r#"[{"q": [0, 0, 0, 0, 0]}, {"qd": [0, 0, 0, 0, 0]}]"#,
    );
    let out = run(&["eval", "--paper-arm", "--states", p.to_str().unwrap()]);
    assert_clean_failure(&out, &["noq.json", "state 1", "`q`"]);

    let p = temp_file("strings.json", r#"[{"q": ["a", 0, 0, 0, 0]}]"#);
    let out = run(&["eval", "--paper-arm", "--states", p.to_str().unwrap()]);
    assert_clean_failure(&out, &["strings.json", "state 0"]);
}

#[test]
fn wrong_q_length_is_a_clean_error() {
    let p = temp_file("short.json", r#"[{"q": [0.1, 0.2, 0.3]}]"#);
    let out = run(&["eval", "--paper-arm", "--states", p.to_str().unwrap()]);
    assert_clean_failure(
        &out,
        &["short.json", "state 0", "`q`", "3 entries", "5 joints"],
    );

    let p = temp_file("shortqd.json", r#"[{"q": [0, 0, 0, 0, 0], "qd": [1]}]"#);
    let out = run(&["eval", "--paper-arm", "--states", p.to_str().unwrap()]);
    assert_clean_failure(&out, &["`qd`", "1 entries"]);
}

#[test]
fn bad_options_are_clean_errors() {
    let p = temp_file("s3.json", r#"[{"q": [0, 0, 0, 0, 0]}]"#);
    let s = p.to_str().unwrap();
    // malformed gravity
    let out = run(&["eval", "--paper-arm", "--gravity", "0,-9.81", "--states", s]);
    assert_clean_failure(&out, &["GX,GY,GZ"]);
    let out = run(&["eval", "--paper-arm", "--gravity", "0,x,0", "--states", s]);
    assert_clean_failure(&out, &["`x`"]);
    // no robot, both robots, --urdf without --tool
    let out = run(&["eval", "--states", s]);
    assert_clean_failure(&out, &["--paper-arm"]);
    let urdf = data("paper_arm.urdf");
    let u = urdf.to_str().unwrap();
    let out = run(&[
        "eval",
        "--paper-arm",
        "--urdf",
        u,
        "--tool",
        "tool",
        "--states",
        s,
    ]);
    assert_clean_failure(&out, &["--paper-arm"]);
    let out = run(&["eval", "--urdf", u, "--states", s]);
    assert_clean_failure(&out, &["--tool"]);
    // no subcommand
    let out = run(&[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!stderr(&out).contains("panicked"));
}

#[test]
fn help_succeeds() {
    let out = run(&["eval", "--help"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("--gravity") && text.contains("--paper-arm"),
        "{text}"
    );
}
