//! `view.html`: the page `simulate` writes beside every run and `eval --view` writes for a
//! states file. Its embedded poses are checked against quantities computed elsewhere: the
//! run's CSV (written by the simulation) and the Pinocchio reference of `paper_arm.json`.

use serde_json::Value;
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
    let d = std::env::temp_dir().join(format!("cga-arm-view-{tag}-{}-{nanos}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn data(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data")
        .join(file)
}

/// The page's embedded run (the JSON of `<script id="run-data">`), after checking that the
/// page is whole and self-contained.
fn page_data(page: &Path) -> Value {
    let html = std::fs::read_to_string(page).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"), "not a page");
    assert!(html.trim_end().ends_with("</html>"), "the page is cut");
    // nothing loaded from elsewhere (no external script, style or image; the browser test
    // also watches the network), and every marker of the template filled
    for needle in [
        "<script src",
        "<link",
        "<img",
        "@@TITLE@@",
        "@@DATA@@",
        "@@VIEW_JS@@",
    ] {
        assert!(!html.contains(needle), "the page holds `{needle}`");
    }
    assert_eq!(
        html.matches("</script>").count(),
        2,
        "two scripts: data, module"
    );
    let open = "<script type=\"application/json\" id=\"run-data\">";
    let start = html.find(open).expect("the data script") + open.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).expect("the data is JSON")
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap_or(f64::NAN))
        .collect()
}

/// The z axis of the unit quaternion `(x, y, z, w)`.
fn z_axis(q: &[f64]) -> [f64; 3] {
    let (x, y, z, w) = (q[0], q[1], q[2], q[3]);
    [
        2.0 * (x * z + w * y),
        2.0 * (y * z - w * x),
        1.0 - 2.0 * (x * x + y * y),
    ]
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

#[test]
fn simulate_writes_a_view_whose_poses_are_the_runs() {
    let dir = temp_dir("sim");
    let out = dir.join("run");
    let o = run(&[
        "simulate",
        "--duration",
        "2",
        "--no-figures",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = page_data(&out.join("view.html"));
    let nj = v["joint_names"].as_array().unwrap().len();
    assert_eq!(nj, 5);
    let t = floats(&v["t"]);
    // 2 s at 1 kHz shown at 100 frames per second: t = 0, 0.01, …, 2
    assert_eq!(t.len(), 201);
    assert!(t.windows(2).all(|w| (w[1] - w[0] - 0.01).abs() < 1e-9));
    let (tool, rot, joints, axes) = (
        floats(&v["tool"]),
        floats(&v["tool_rotation"]),
        floats(&v["joints"]),
        floats(&v["axes"]),
    );
    let (reference, plots) = (floats(&v["reference"]), &v["plots"]);
    assert_eq!((tool.len(), rot.len()), (3 * t.len(), 4 * t.len()));
    assert_eq!(
        (joints.len(), axes.len()),
        (3 * nj * t.len(), 3 * nj * t.len())
    );
    assert_eq!(reference.len(), 3 * t.len());

    // the run's CSV, written by the simulation: tool point (cm) and z axis per sample
    let mut rdr = csv::Reader::from_path(out.join("run.csv")).unwrap();
    let header: Vec<String> = rdr.headers().unwrap().iter().map(str::to_string).collect();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<Vec<f64>> = rdr
        .records()
        .map(|r| r.unwrap().iter().map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2001);
    let (mut worst_pos, mut worst_dir, mut worst_ref) = (0.0_f64, 0.0_f64, 0.0_f64);
    for (k, &tk) in t.iter().enumerate() {
        let row = &rows[10 * k];
        assert!((row[col("t")] - tk).abs() < 1e-9);
        let cm = |c: &str| row[col(c)] / 100.0;
        worst_pos = worst_pos.max(max_diff(
            &tool[3 * k..3 * k + 3],
            &[cm("x"), cm("y"), cm("z")],
        ));
        let z = z_axis(&rot[4 * k..4 * k + 4]);
        worst_dir = worst_dir.max(max_diff(
            &z,
            &[row[col("dx")], row[col("dy")], row[col("dz")]],
        ));
        worst_ref = worst_ref.max(max_diff(
            &reference[3 * k..3 * k + 3],
            &[cm("x_ref"), cm("y_ref"), cm("z_ref")],
        ));
        for j in 0..nj {
            let a = &axes[3 * (nj * k + j)..3 * (nj * k + j) + 3];
            let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            assert!(
                (norm - 1.0).abs() < 1e-3,
                "axis {j} at frame {k}: |a| = {norm}"
            );
        }
    }
    // the page's numbers are rounded to 10 µm and 1e-4
    assert!(worst_pos < 1e-5, "tool vs run.csv: {worst_pos} m");
    assert!(worst_dir < 1e-3, "tool z axis vs run.csv: {worst_dir}");
    assert!(worst_ref < 1e-5, "reference vs run.csv: {worst_ref} m");
    // the robot moves: the tool travels along the reference's ellipse
    let travel = max_diff(&tool[..3], &tool[3 * 150..3 * 150 + 3]);
    assert!(travel > 0.02, "the tool moved {travel} m in 1.5 s");

    let pt = floats(&plots["t"]);
    assert_eq!(pt.len(), 2001, "2001 samples fit in the plots whole");
    let e_pos = floats(&plots["e_pos"]);
    let tau = plots["tau"].as_array().unwrap();
    assert_eq!(tau.len(), 5);
    for (k, row) in rows.iter().enumerate() {
        let e = row[col("e_pos")];
        assert!(
            (e_pos[k] - e).abs() <= 1e-3 * e.abs() + 1e-12,
            "e_pos at {k}"
        );
        let tau1 = tau[0][k].as_f64().unwrap();
        assert!((tau1 - row[col("tau1")]).abs() <= 1e-3 * row[col("tau1")].abs() + 1e-12);
    }
}

#[test]
fn the_default_run_s_view_is_under_five_megabytes() {
    let dir = temp_dir("size");
    let out = dir.join("run");
    let o = run(&["simulate", "--no-figures", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let size = std::fs::metadata(out.join("view.html")).unwrap().len();
    eprintln!("view.html of the default 10 s run: {size} bytes");
    assert!(size < 5_000_000, "{size} bytes");
    let v = page_data(&out.join("view.html"));
    assert_eq!(v["t"].as_array().unwrap().len(), 1001);
    assert!(v["stopped"].is_null());
}

#[test]
fn eval_view_poses_match_the_pinocchio_reference() {
    let dir = temp_dir("eval");
    let page = dir.join("states.html");
    let states = data("paper_arm.json");
    let o = run(&[
        "eval",
        "--urdf",
        data("paper_arm.urdf").to_str().unwrap(),
        "--tool",
        "tool",
        "--gravity",
        "0,-9.81,0",
        "--states",
        states.to_str().unwrap(),
        "--view",
        page.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!o.stdout.is_empty(), "the JSON is still printed");
    let v = page_data(&page);
    assert!(v["plots"].is_null());
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(&states).unwrap()).unwrap();
    let refs = reference["states"].as_array().unwrap();
    let (t, tool, rot, joints, axes) = (
        floats(&v["t"]),
        floats(&v["tool"]),
        floats(&v["tool_rotation"]),
        floats(&v["joints"]),
        floats(&v["axes"]),
    );
    assert_eq!(t.len(), refs.len());
    // the view's up is against the given gravity
    assert_eq!(floats(&v["up"]), vec![0.0, 1.0, 0.0]);
    let nj = 5;
    for (k, r) in refs.iter().enumerate() {
        assert_eq!(t[k], k as f64);
        let p = floats(&r["tool_position"]);
        assert!(
            max_diff(&tool[3 * k..3 * k + 3], &p) < 1e-5,
            "state {k}: tool"
        );
        let z = floats(&r["tool_z_axis"]);
        assert!(
            max_diff(&z_axis(&rot[4 * k..4 * k + 4]), &z) < 1e-3,
            "state {k}: z"
        );
        for j in 0..nj {
            let ax = &r["joint_axes"][j];
            let (point, dir) = (floats(&ax["point"]), floats(&ax["direction"]));
            let a = &axes[3 * (nj * k + j)..3 * (nj * k + j) + 3];
            assert!(
                max_diff(a, &dir) < 1e-3,
                "state {k}, joint {j}: {a:?} vs {dir:?}"
            );
            // the drawn joint origin lies on Pinocchio's joint axis
            let o = &joints[3 * (nj * k + j)..3 * (nj * k + j) + 3];
            let d: Vec<f64> = (0..3).map(|i| o[i] - point[i]).collect();
            let along: f64 = (0..3).map(|i| d[i] * dir[i]).sum();
            let off: f64 = (0..3)
                .map(|i| (d[i] - along * dir[i]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(
                off < 1e-4,
                "state {k}, joint {j}: origin {off} m off the axis"
            );
        }
    }
}

#[test]
fn eval_view_to_an_unwritable_place_is_a_clean_error() {
    let dir = temp_dir("bad");
    let page = dir.join("no/such/folder/view.html");
    let o = run(&[
        "eval",
        "--paper-arm",
        "--states",
        data("paper_arm.json").to_str().unwrap(),
        "--view",
        page.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--view") && err.contains("view.html"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn eval_of_a_whole_tree_writes_its_view_with_the_tree() {
    let dir = std::env::temp_dir().join(format!("cga-arm-tree-view-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/branched_arm.urdf"
    );
    let model = cga_robotics::model::Model::from_urdf_tree_file(
        urdf,
        nalgebra::Vector3::new(0.0, 0.0, -9.81),
    )
    .unwrap();
    let states = dir.join("states.json");
    let q = vec![0.1; model.nq()];
    std::fs::write(&states, serde_json::json!([{ "q": q }]).to_string()).unwrap();
    let view = dir.join("view.html");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cga-arm"))
        .args(["eval", "--urdf", urdf, "--tree", "--states"])
        .arg(&states)
        .arg("--view")
        .arg(&view)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(&view).unwrap();
    // the parents of the tree, as the model has them (a gripper and a head branch off)
    let parents: Vec<String> = model
        .parents()
        .iter()
        .map(|p| p.map_or("-1".to_string(), |p| p.to_string()))
        .collect();
    assert!(model
        .parents()
        .iter()
        .enumerate()
        .any(|(i, p)| *p != i.checked_sub(1)));
    assert!(
        html.contains(&format!("\"parents\":[{}]", parents.join(","))),
        "parents missing"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
