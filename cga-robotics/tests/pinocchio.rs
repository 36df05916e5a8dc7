//! Every field of the reference files (Pinocchio 4.1.0 for the paper arm, an independent
//! numpy model for the other test robots) against `eval`, to 1e-9 relative per field and
//! state: `max|ours − ref| / max|ref|` (the absolute error when the reference is all zeros).
//! Run with `--nocapture` to see the table of the largest error per field.

use cga_robotics::chain::Chain;
use cga_robotics::eval::{eval_states, parse_states};
use cga_robotics::model::Model;
use nalgebra::Vector3;
use serde_json::Value;
use std::path::PathBuf;

const TOLERANCE: f64 = 1e-9;

/// The fields compared, as named in the reference files.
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

fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

fn flatten(v: &Value, out: &mut Vec<f64>) {
    match v {
        Value::Number(x) => out.push(x.as_f64().unwrap()),
        Value::Array(a) => a.iter().for_each(|x| flatten(x, out)),
        // objects (joint axes): point then direction, whatever the key order
        Value::Object(o) => {
            for key in ["point", "direction"] {
                flatten(&o[key], out);
            }
            assert_eq!(o.len(), 2, "unexpected object {o:?}");
        }
        other => panic!("unexpected value {other}"),
    }
}

fn relative_error(ours: &Value, reference: &Value) -> f64 {
    let (mut a, mut b) = (Vec::new(), Vec::new());
    flatten(ours, &mut a);
    flatten(reference, &mut b);
    assert_eq!(a.len(), b.len(), "shape differs: {ours} vs {reference}");
    let scale = b.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let err = a
        .iter()
        .zip(&b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    if scale == 0.0 {
        err
    } else {
        err / scale
    }
}

/// Compares every state of `file` with `model`; prints the table and returns the worst error.
fn check(label: &str, model: &Model, file: &str) -> f64 {
    let text = std::fs::read_to_string(data_dir().join(file)).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let states = parse_states(&text).unwrap();
    let ours = eval_states(model, &states).unwrap();
    let ref_states = reference["states"].as_array().unwrap();
    assert_eq!(ours.len(), ref_states.len());
    let mut worst_overall = 0.0_f64;
    let mut table = format!("{label} ({} states, tolerance {TOLERANCE:e})\n", ours.len());
    let mut failures = Vec::new();
    for field in FIELDS {
        let mut worst = (0.0_f64, 0);
        for (i, (o, r)) in ours.iter().zip(ref_states).enumerate() {
            let o = serde_json::to_value(o).unwrap();
            let e = relative_error(&o[field], &r[field]);
            if e > worst.0 || e.is_nan() {
                worst = (e, i);
            }
        }
        table.push_str(&format!(
            "  {field:<22} {:>10.3e}  (state {})\n",
            worst.0, worst.1
        ));
        if worst.0.is_nan() || worst.0 > TOLERANCE {
            failures.push(format!("{field}: {:e} at state {}", worst.0, worst.1));
        }
        worst_overall = worst_overall.max(worst.0);
    }
    eprintln!("{table}");
    assert!(failures.is_empty(), "{label}: {failures:?}");
    worst_overall
}

fn gravity_of(file: &str) -> Vector3<f64> {
    let text = std::fs::read_to_string(data_dir().join(file)).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    let g: Vec<f64> = serde_json::from_value(v["gravity"].clone()).unwrap();
    Vector3::new(g[0], g[1], g[2])
}

fn urdf_model(file: &str) -> Option<Model> {
    let json = data_dir().join(file);
    if !json.exists() {
        eprintln!("{file} not present: skipped");
        return None;
    }
    let text = std::fs::read_to_string(&json).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    let urdf = data_dir().join(v["robot"].as_str().unwrap());
    let tool = v["tool_frame"].as_str().unwrap();
    Some(Model::from_urdf_file(urdf, tool, gravity_of(file)).unwrap())
}

#[test]
fn paper_arm_from_urdf_matches_pinocchio() {
    let model = urdf_model("paper_arm.json").expect("paper_arm.json is required");
    check("paper arm (URDF) vs Pinocchio", &model, "paper_arm.json");
}

#[test]
fn paper_arm_from_constructor_matches_pinocchio() {
    let model = Model::paper_arm();
    assert_eq!(model.gravity(), gravity_of("paper_arm.json"));
    check(
        "paper arm (Chain::paper_arm) vs Pinocchio",
        &model,
        "paper_arm.json",
    );
    // the same chain through from_chain with the file's gravity
    let model = Model::from_chain(&Chain::paper_arm(), gravity_of("paper_arm.json")).unwrap();
    check(
        "paper arm (Model::from_chain) vs Pinocchio",
        &model,
        "paper_arm.json",
    );
}

#[test]
fn rotated_arm_matches_reference() {
    if let Some(model) = urdf_model("rotated_arm.json") {
        check(
            "rotated arm (URDF) vs numpy reference",
            &model,
            "rotated_arm.json",
        );
    }
}

#[test]
fn prismatic_arm_matches_reference() {
    if let Some(model) = urdf_model("prismatic_arm.json") {
        check(
            "prismatic arm (URDF) vs numpy reference",
            &model,
            "prismatic_arm.json",
        );
    }
}
