//! Tests of `cga_robotics::record` (CSV, summary) and `cga_arm::plot` (figures) on
//! synthetic runs.

use std::path::{Path, PathBuf};
use std::time::Instant;

use cga_arm::plot::{write_figures, PlotError};
use cga_robotics::record::{csv_header, RecordError, RunRecord, Sample};

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// A fresh, empty directory under the system temp dir.
fn temp_dir(tag: &str) -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let dir = std::env::temp_dir().join(format!(
        "cga-record-plot-{tag}-{}-{nanos}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn axpy(a: f64, x: [f64; 3], y: [f64; 3]) -> [f64; 3] {
    [a * x[0] + y[0], a * x[1] + y[1], a * x[2] + y[2]]
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = norm(v);
    [v[0] / n, v[1] / n, v[2] / n]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    norm(cross(a, b)).atan2(dot).to_degrees()
}

/// A 2-joint planar arm (links 20 cm and 15 cm, base at the origin, plane z = 0) moving
/// analytically; the reference is offset from the actual tool point by an exponentially
/// decaying error (5 cm · e^{−2t}) and the reference direction is rotated from the actual one by
/// 30° · e^{−3t}.
fn planar_record(samples: usize, dt: f64) -> RunRecord {
    let (l1, l2) = (20.0, 15.0);
    let mut rec = RunRecord::with_capacity(2, samples);
    for k in 0..samples {
        let t = k as f64 * dt;
        let q = vec![0.5 + 0.3 * t.sin(), 0.8 + 0.2 * (2.0 * t).cos()];
        let qd = vec![0.3 * t.cos(), -0.4 * (2.0 * t).sin()];
        let elbow = [l1 * q[0].cos(), l1 * q[0].sin(), 0.0];
        let a = q[0] + q[1];
        let pos = [elbow[0] + l2 * a.cos(), elbow[1] + l2 * a.sin(), 0.0];
        let dir = [a.cos(), a.sin(), 0.0];
        let e = 5.0 * (-2.0 * t).exp();
        let off = [0.6 * e, 0.0, 0.8 * e];
        let pos_ref = sub(pos, off);
        let b = a + (30.0_f64 * (-3.0 * t).exp()).to_radians();
        let dir_ref = [b.cos(), b.sin(), 0.0];
        rec.push(Sample {
            t,
            q,
            qd,
            tau: vec![
                2.0 * (-t).exp() * (3.0 * t).cos() + 0.1,
                -(-t).exp() + 0.05 * (5.0 * t).sin(),
            ],
            pos,
            dir,
            pos_ref,
            dir_ref,
            e_pos: norm(sub(pos, pos_ref)),
            e_ang: angle_deg(dir, dir_ref),
            s: vec![(-4.0 * t).exp(), -0.5 * (-4.0 * t).exp()],
            mu: vec![0.01 * t.sin(), -0.02 * t.cos()],
            skeleton: vec![[0.0, 0.0, 0.0], elbow, pos],
        });
    }
    rec.limits = Some(vec![(-3.0, 3.0), (-3.0, 3.0)]);
    rec
}

/// A run shaped like the paper's (5 joints, 10 s at 1 kHz, the reference circle
/// `[7 cos 2t, 24, 14 + 5 sin 2t]` cm and direction `(0, 1, −1)/√2`), built analytically: the
/// tool point converges to the reference from 12 cm away. The stick figure is the paper's arm:
/// a fixed first link from `x1 = (0, 25, 0)` to the shoulder `x2 = x3 = (−15.3, 25, 0)`, the
/// upper arm (15.2 cm) to the wrist `x4 = x5`, the forearm (22.78 cm) to the tool point; the
/// wrist comes from a two-link inverse kinematics with the elbow pointing down.
fn paper_like_record(samples: usize, dt: f64) -> RunRecord {
    let base = [0.0, 25.0, 0.0];
    let shoulder = [-15.3, 25.0, 0.0];
    let (upper, fore) = (15.2, 22.78);
    let dir_ref = unit([0.0, 1.0, -1.0]);
    let mut rec = RunRecord::with_capacity(5, samples);
    for k in 0..samples {
        let t = k as f64 * dt;
        let pos_ref = [7.0 * (2.0 * t).cos(), 24.0, 14.0 + 5.0 * (2.0 * t).sin()];
        let decay = (-2.5 * t).exp();
        let off = [
            -8.0 * decay + 0.004 * (2.0 * t).cos(),
            5.0 * decay + 0.003 * (3.0 * t).sin(),
            -6.0 * decay,
        ];
        let pos = axpy(1.0, off, pos_ref);
        let dir = unit(axpy((-3.0 * t).exp(), [0.5, 0.0, 0.3], dir_ref));
        // Two-link IK shoulder → wrist → tool point, wrist (the elbow of this picture) down.
        let sp = sub(pos, shoulder);
        let d = norm(sp).clamp(fore - upper + 1e-9, upper + fore - 1e-9);
        let u = unit(sp);
        let a = (upper * upper - fore * fore + d * d) / (2.0 * d);
        let h = (upper * upper - a * a).max(0.0).sqrt();
        let v = unit(cross(cross(u, [0.0, -1.0, 0.3]), u));
        let wrist = axpy(h, v, axpy(a, u, shoulder));
        let q: Vec<f64> = (0..5)
            .map(|j| 0.2 * (j as f64 + 1.0) * decay + 0.4 * (2.0 * t + j as f64).sin())
            .collect();
        let qd: Vec<f64> = (0..5).map(|j| 0.8 * (2.0 * t + j as f64).cos()).collect();
        let tau: Vec<f64> = (0..5)
            .map(|j| {
                let jf = j as f64;
                (0.8 - 0.12 * jf) * (-3.0 * t).exp() * (6.0 * t + jf).cos()
                    + 0.25 * (2.0 * t + jf).sin() / (1.0 + jf)
                    + 0.002 * (900.0 * t + jf).sin()
            })
            .collect();
        rec.push(Sample {
            t,
            q: q.clone(),
            qd,
            tau,
            pos,
            dir,
            pos_ref,
            dir_ref,
            e_pos: norm(sub(pos, pos_ref)),
            e_ang: angle_deg(dir, dir_ref),
            s: q.iter().map(|x| 0.1 * x * decay).collect(),
            mu: q.iter().map(|x| 0.01 * x).collect(),
            skeleton: vec![base, shoulder, shoulder, wrist, wrist, pos],
        });
    }
    rec.limits = Some(vec![(-2.5, 2.5); 5]);
    rec
}

/// Bit pattern of `x`, with every NaN mapped to one (the CSV writes "NaN": sign and payload of
/// a NaN are not kept).
fn key(x: f64) -> u64 {
    if x.is_nan() {
        f64::NAN.to_bits()
    } else {
        x.to_bits()
    }
}

/// Bitwise equality of two records' CSV content (NaN-safe).
fn assert_same_csv_content(a: &RunRecord, b: &RunRecord) {
    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|&x| key(x)).collect()
    }
    fn bits3(v: &[[f64; 3]]) -> Vec<u64> {
        v.iter().flatten().map(|&x| key(x)).collect()
    }
    fn bitsn(v: &[Vec<f64>]) -> Vec<Vec<u64>> {
        v.iter().map(|r| bits(r)).collect()
    }
    assert_eq!(a.joints, b.joints);
    assert_eq!(bits(&a.t), bits(&b.t), "t");
    assert_eq!(bitsn(&a.q), bitsn(&b.q), "q");
    assert_eq!(bitsn(&a.qd), bitsn(&b.qd), "qd");
    assert_eq!(bitsn(&a.tau), bitsn(&b.tau), "tau");
    assert_eq!(bits3(&a.pos), bits3(&b.pos), "pos");
    assert_eq!(bits3(&a.dir), bits3(&b.dir), "dir");
    assert_eq!(bits3(&a.pos_ref), bits3(&b.pos_ref), "pos_ref");
    assert_eq!(bits3(&a.dir_ref), bits3(&b.dir_ref), "dir_ref");
    assert_eq!(bits(&a.e_pos), bits(&b.e_pos), "e_pos");
    assert_eq!(bits(&a.e_ang), bits(&b.e_ang), "e_ang");
    assert_eq!(bitsn(&a.s), bitsn(&b.s), "s");
    assert_eq!(bitsn(&a.mu), bitsn(&b.mu), "mu");
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + b.abs())
}

macro_rules! assert_close {
    ($a:expr, $b:expr) => {{
        let (a, b): (f64, f64) = ($a, $b);
        assert!(close(a, b), "{} = {a}, expected {b}", stringify!($a));
    }};
}

// ---------------------------------------------------------------------------------------------
// RunRecord basics
// ---------------------------------------------------------------------------------------------

#[test]
fn push_len_and_validate() {
    let rec = planar_record(11, 0.1);
    assert_eq!(rec.len(), 11);
    assert!(!rec.is_empty());
    assert_eq!(rec.skeleton.len(), 11);
    rec.validate().unwrap();
    let s = rec.sample(3).unwrap();
    assert_eq!(s.t, rec.t[3]);
    assert_eq!(s.q, rec.q[3]);
    assert!(rec.sample(11).is_none());
    assert!(RunRecord::new(5).is_empty());

    let mut bad = rec.clone();
    bad.e_ang.pop();
    let err = bad.validate().unwrap_err();
    assert!(matches!(err, RecordError::Inconsistent(_)));
    assert!(err.to_string().contains("e_ang"), "{err}");

    let mut bad = rec.clone();
    bad.tau[4].push(1.0);
    assert!(bad.validate().unwrap_err().to_string().contains("tau"));
}

#[test]
#[should_panic(expected = "joints")]
fn push_rejects_wrong_joint_count() {
    let mut rec = RunRecord::new(3);
    rec.push(Sample {
        q: vec![0.0; 2],
        qd: vec![0.0; 3],
        tau: vec![0.0; 3],
        s: vec![0.0; 3],
        mu: vec![0.0; 3],
        ..Sample::default()
    });
}

// ---------------------------------------------------------------------------------------------
// CSV
// ---------------------------------------------------------------------------------------------

#[test]
fn csv_header_is_exact() {
    assert_eq!(
        csv_header(2),
        "t,q1,q2,qd1,qd2,tau1,tau2,x,y,z,dx,dy,dz,x_ref,y_ref,z_ref,dx_ref,dy_ref,dz_ref,\
         e_pos,e_ang,s1,s2,mu1,mu2"
    );
    assert_eq!(
        csv_header(5),
        "t,q1,q2,q3,q4,q5,qd1,qd2,qd3,qd4,qd5,tau1,tau2,tau3,tau4,tau5,x,y,z,dx,dy,dz,\
         x_ref,y_ref,z_ref,dx_ref,dy_ref,dz_ref,e_pos,e_ang,s1,s2,s3,s4,s5,mu1,mu2,mu3,mu4,mu5"
    );
}

#[test]
fn csv_round_trip_is_exact() {
    let dir = temp_dir("csv");
    let path = dir.join("run.csv");
    let rec = planar_record(501, 0.002);
    rec.write_csv(&path).unwrap();

    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,q1,q2,qd1,qd2,tau1,tau2,x,y,z,dx,dy,dz,x_ref,y_ref,z_ref,dx_ref,dy_ref,dz_ref,\
         e_pos,e_ang,s1,s2,mu1,mu2"
    );
    assert_eq!(lines.clone().count(), 501);
    assert!(lines.all(|l| l.split(',').count() == 25));

    let back = RunRecord::read_csv(&path).unwrap();
    assert_eq!(back.len(), rec.len());
    assert!(back.skeleton.is_empty());
    assert!(back.limits.is_none() && back.stopped.is_none());
    assert_same_csv_content(&rec, &back);
    // And plain equality once the fields the CSV does not carry are dropped.
    let mut expect = rec.clone();
    expect.skeleton.clear();
    expect.limits = None;
    assert_eq!(back, expect);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn csv_round_trip_extreme_values() {
    let dir = temp_dir("csv-extreme");
    let path = dir.join("extreme.csv");
    let specials = [
        0.0,
        -0.0,
        0.1 + 0.2,
        1e-300,
        5e-324,
        f64::MAX,
        -f64::MIN_POSITIVE,
        123_456_789.123_456_79,
        1e16,
        -2.5e-7,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        std::f64::consts::PI,
    ];
    let mut rec = RunRecord::new(1);
    for (k, &x) in specials.iter().enumerate() {
        rec.push(Sample {
            t: k as f64 * 1e-3,
            q: vec![x],
            qd: vec![-x],
            tau: vec![x * 0.5],
            pos: [x, 1.0 / 3.0, -x],
            dir: [x, x, x],
            pos_ref: [2.0 * x, 0.0, 1.0],
            dir_ref: [0.0, x, 0.0],
            e_pos: x,
            e_ang: -x,
            s: vec![x],
            mu: vec![x / 7.0],
            skeleton: Vec::new(),
        });
    }
    rec.write_csv(&path).unwrap();
    let back = RunRecord::read_csv(&path).unwrap();
    assert_same_csv_content(&rec, &back);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn csv_errors_name_the_file_and_do_not_panic() {
    let dir = temp_dir("csv-bad");

    let missing = dir.join("missing.csv");
    let err = RunRecord::read_csv(&missing).unwrap_err();
    assert!(matches!(err, RecordError::Io { .. }));
    assert!(err.to_string().contains("missing.csv"), "{err}");

    let cases: [(&str, String, usize); 5] = [
        ("empty.csv", String::new(), 1),
        ("header.csv", "t,q1,oops\n1,2,3\n".into(), 1),
        (
            "wrong_names.csv",
            csv_header(2).replace("tau1", "tau9") + "\n",
            1,
        ),
        (
            "short_row.csv",
            format!("{}\n{}\n1,2,3\n", csv_header(1), vec!["0"; 20].join(",")),
            3,
        ),
        (
            "not_a_number.csv",
            format!("{}\n{},abc\n", csv_header(1), vec!["0"; 19].join(",")),
            2,
        ),
    ];
    for (name, content, line) in cases {
        let path = dir.join(name);
        std::fs::write(&path, content).unwrap();
        let err = RunRecord::read_csv(&path).unwrap_err();
        match &err {
            RecordError::Parse { line: l, .. } => assert_eq!(*l, line, "{name}: {err}"),
            other => panic!("{name}: expected a parse error, got {other:?}"),
        }
        let msg = err.to_string();
        assert!(msg.contains(name), "{msg}");
    }

    // Writing into a directory that does not exist.
    let err = planar_record(3, 0.1)
        .write_csv(dir.join("no/such/dir/run.csv"))
        .unwrap_err();
    assert!(matches!(err, RecordError::Io { .. }));
    assert!(err.to_string().contains("run.csv"), "{err}");

    // An inconsistent record is refused, not written half.
    let mut bad = planar_record(3, 0.1);
    bad.mu.pop();
    assert!(matches!(
        bad.write_csv(dir.join("bad.csv")),
        Err(RecordError::Inconsistent(_))
    ));
    std::fs::remove_dir_all(&dir).ok();
}

// ---------------------------------------------------------------------------------------------
// Summary
// ---------------------------------------------------------------------------------------------

/// Nine samples, 0.5 s apart, with hand-picked errors, torques and joint positions.
fn constructed_record() -> RunRecord {
    let e_pos = [5.0, 2.0, 0.08, 0.5, 0.06, 0.03, 0.04, 0.02, 0.01];
    let e_ang = [30.0, 10.0, 0.5, 0.5, 2.0, 0.4, 0.3, 0.2, 0.1];
    let tau1 = [0.0, 1.0, -3.0, 2.0, 2.0, 0.5, 0.5, 0.5, 0.5];
    let tau2 = [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, -0.4, 0.1, 0.1];
    let q1 = [0.0, 0.5, 0.9, 1.0, 1.2, 0.8, 0.7, 1.5, 0.0];
    let q2 = [0.2, 0.2, 0.2, -0.6, 0.0, 0.0, 0.9, 0.0, 0.0];
    let mut rec = RunRecord::new(2);
    for k in 0..9 {
        rec.push(Sample {
            t: 0.5 * k as f64,
            q: vec![q1[k], q2[k]],
            qd: vec![0.0, 0.0],
            tau: vec![tau1[k], tau2[k]],
            e_pos: e_pos[k],
            e_ang: e_ang[k],
            s: vec![0.0, 0.0],
            mu: vec![0.0, 0.0],
            ..Sample::default()
        });
    }
    rec.limits = Some(vec![(-1.0, 1.0), (-0.5, 0.5)]);
    rec
}

#[test]
fn summary_of_a_constructed_case() {
    let rec = constructed_record();
    let s = rec.summarize(0.1, 1.0);
    assert_eq!(s.joints, 2);
    assert_eq!(s.samples, 9);
    assert_close!(s.duration, 4.0);
    assert!(s.stopped.is_none());
    // Outside the tolerances at k = 0, 1, 3 (e_pos 0.5) and 4 (e_ang 2°); k = 2 is inside but
    // the run leaves again. Settled from k = 5, t = 2.5 s.
    assert_eq!(s.settling_time, Some(2.5));
    let a = s.after_settling.as_ref().unwrap();
    assert_eq!(a.samples, 4);
    assert_eq!(a.from, 2.5);
    assert_close!(a.rms_pos_cm, (30e-4_f64 / 4.0).sqrt());
    assert_close!(a.max_pos_cm, 0.04);
    assert_close!(a.rms_ang_deg, (0.30_f64 / 4.0).sqrt());
    assert_close!(a.max_ang_deg, 0.4);
    // After 2 s: k = 4..8.
    let b = s.after_2s.as_ref().unwrap();
    assert_eq!(b.samples, 5);
    assert_eq!(b.from, 2.0);
    assert_close!(b.rms_pos_cm, (66e-4_f64 / 5.0).sqrt());
    assert_close!(b.max_pos_cm, 0.06);
    assert_close!(b.rms_ang_deg, (4.30_f64 / 5.0).sqrt());
    assert_close!(b.max_ang_deg, 2.0);
    assert_eq!(s.final_e_pos_cm, Some(0.01));
    assert_eq!(s.final_e_ang_deg, Some(0.1));
    assert_eq!(s.max_e_pos_cm, Some(5.0));
    assert_eq!(s.max_e_ang_deg, Some(30.0));
    // Torques.
    assert_eq!(s.peak_tau, vec![3.0, 0.4]);
    assert_eq!(s.peak_tau_overall, 3.0);
    assert_eq!(s.peak_tau_joint, Some(1));
    assert_close!(s.tau_total_variation[0], 1.0 + 4.0 + 5.0 + 0.0 + 1.5);
    assert_close!(s.tau_total_variation[1], 1.0);
    // Limits: q2 = −0.6 < −0.5 at t = 1.5 s first; q1 = 1.0 is on the limit (allowed), 1.2 at
    // t = 2.0 s is out; q2 = 0.9 later and q1 = 1.5 later do not count again.
    let v = s.limit_violations.as_ref().unwrap();
    assert_eq!(v.len(), 2);
    assert_eq!((v[0].joint, v[0].time, v[0].value), (2, 1.5, -0.6));
    assert_eq!((v[0].lower, v[0].upper), (-0.5, 0.5));
    assert_eq!((v[1].joint, v[1].time, v[1].value), (1, 2.0, 1.2));
    assert!(s.left_limits());

    // Display: short, human-readable, mentions the key numbers.
    let text = s.to_string();
    assert!(text.lines().count() <= 10, "{text}");
    assert!(text.contains("2.500 s"), "{text}");
    assert!(text.contains("joint 2 at t = 1.500 s"), "{text}");
    assert!(text.contains("completed"), "{text}");
    // Serialisable.
    let json = serde_json::to_value(&s).unwrap();
    assert_eq!(json["settling_time"], 2.5);
    assert_eq!(json["limit_violations"][0]["joint"], 2);
}

#[test]
fn summary_edge_cases() {
    // Never settles: the last sample is outside.
    let mut rec = constructed_record();
    *rec.e_pos.last_mut().unwrap() = 0.2;
    let s = rec.summarize(0.1, 1.0);
    assert_eq!(s.settling_time, None);
    assert!(s.after_settling.is_none());
    assert!(s.after_2s.is_some());
    assert!(s.to_string().contains("never"));

    // Settled from the first sample.
    let s = constructed_record().summarize(100.0, 100.0);
    assert_eq!(s.settling_time, Some(0.0));
    assert_eq!(s.after_settling.unwrap().samples, 9);

    // Tolerances are strict: an error equal to the tolerance is outside.
    let s = constructed_record().summarize(0.01, 1.0);
    assert_eq!(s.settling_time, None);

    // Stopped early: no settling claimed, the reason is reported.
    let mut rec = constructed_record();
    rec.stopped = Some("non-finite state at t = 4 s".into());
    let s = rec.summarize(0.1, 1.0);
    assert_eq!(s.settling_time, None);
    assert_eq!(s.stopped.as_deref(), Some("non-finite state at t = 4 s"));
    assert!(s.to_string().contains("STOPPED EARLY"));

    // No limits given / all within.
    let mut rec = constructed_record();
    rec.limits = None;
    let s = rec.summarize(0.1, 1.0);
    assert!(s.limit_violations.is_none() && !s.left_limits());
    rec.limits = Some(vec![(-10.0, 10.0); 2]);
    let s = rec.summarize(0.1, 1.0);
    assert_eq!(s.limit_violations, Some(vec![]));
    assert!(!s.left_limits());

    // Shorter than 2 s: no after-2-s statistics.
    let s = planar_record(10, 0.1).summarize(1.0, 1.0);
    assert!(s.after_2s.is_none());

    // Empty record: no panic.
    let s = RunRecord::new(3).summarize(0.1, 0.1);
    assert_eq!(s.samples, 0);
    assert_eq!(s.settling_time, None);
    assert_eq!(s.peak_tau, vec![0.0; 3]);
    assert_eq!(s.peak_tau_joint, None);
    let _ = s.to_string();

    // NaN torque is not hidden.
    let mut rec = constructed_record();
    rec.tau[8][1] = f64::NAN;
    let s = rec.summarize(0.1, 1.0);
    assert!(s.peak_tau[1].is_nan() && s.peak_tau_overall.is_nan());
}

#[test]
fn summary_of_the_planar_run() {
    // e_pos = 5 e^{−2t}: below 0.1 cm for t > ln(50)/2 ≈ 1.956 s; e_ang = 30° e^{−3t} is below
    // 1° much earlier. With samples every 10 ms the settling time is the first sample past.
    let rec = planar_record(401, 0.01);
    let s = rec.summarize(0.1, 1.0);
    let ts = s.settling_time.unwrap();
    assert!((ts - 1.96).abs() < 1e-9, "{ts}");
    let b = s.after_2s.unwrap();
    assert!((b.max_pos_cm - 5.0 * (-4.0_f64).exp()).abs() < 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Figures
// ---------------------------------------------------------------------------------------------

const EXPECTED_FILES: [&str; 11] = [
    "fig1a_position.png",
    "fig1a_position.svg",
    "fig1b_orientation.png",
    "fig1b_orientation.svg",
    "fig1c_errors.png",
    "fig1c_errors.svg",
    "torques.png",
    "torques.svg",
    "fig2_snapshots.png",
    "fig2_snapshots.svg",
    "arm.gif",
];

fn check_figure_files(dir: &Path, written: &[PathBuf]) {
    for name in EXPECTED_FILES {
        let path = dir.join(name);
        assert!(written.contains(&path), "{name} not reported");
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        if name.ends_with(".png") {
            assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "{name}");
        } else if name.ends_with(".gif") {
            assert!(bytes.starts_with(b"GIF89a"), "{name}");
        } else {
            let text = String::from_utf8_lossy(&bytes);
            assert!(text.contains("<svg"), "{name}");
        }
    }
    assert_eq!(written.len(), EXPECTED_FILES.len());
}

#[test]
fn figures_are_written() {
    let dir = temp_dir("fig");
    let rec = planar_record(2001, 0.002);
    let written = write_figures(&rec, &dir).unwrap();
    check_figure_files(&dir, &written);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn figures_without_skeleton_and_stopped_run() {
    // Read back from CSV (no skeleton), and cut short with a reason.
    let dir = temp_dir("fig-csv");
    let mut rec = planar_record(300, 0.002);
    rec.write_csv(dir.join("run.csv")).unwrap();
    rec = RunRecord::read_csv(dir.join("run.csv")).unwrap();
    rec.stopped = Some("divergence: e_pos > 100 cm".into());
    // A diverging tail with non-finite values must not break the plots.
    rec.e_pos[299] = f64::INFINITY;
    rec.tau[298][0] = f64::NAN;
    rec.e_ang[297] = 0.0;
    let out = dir.join("figs");
    let written = write_figures(&rec, &out).unwrap();
    check_figure_files(&out, &written);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn single_sample_record_plots() {
    let dir = temp_dir("fig-one");
    let rec = planar_record(1, 0.001);
    let written = write_figures(&rec, &dir).unwrap();
    check_figure_files(&dir, &written);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn figure_errors() {
    let dir = temp_dir("fig-err");
    // Empty record.
    assert!(matches!(
        write_figures(&RunRecord::new(2), &dir),
        Err(PlotError::Empty)
    ));
    // Inconsistent record.
    let mut bad = planar_record(10, 0.01);
    bad.pos.pop();
    assert!(matches!(
        write_figures(&bad, &dir),
        Err(PlotError::Record(RecordError::Inconsistent(_)))
    ));
    // The output "directory" is a file.
    let file = dir.join("a_file");
    std::fs::write(&file, b"x").unwrap();
    let err = write_figures(&planar_record(10, 0.01), &file.join("sub")).unwrap_err();
    assert!(matches!(err, PlotError::Dir { .. }), "{err:?}");
    assert!(err.to_string().contains("a_file"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Renders the figures of a paper-sized run (10 001 samples, 5 joints) and reports the time.
/// `cargo test --release -p cga-robotics --test record_plot -- --ignored --nocapture`; set
/// `CGA_FIGURE_DIR` to keep the figures.
#[test]
#[ignore = "timing run; use --release"]
fn render_time_paper_sized_run() {
    let rec = paper_like_record(10_001, 1e-3);
    let keep = std::env::var_os("CGA_FIGURE_DIR");
    let dir = match &keep {
        Some(d) => PathBuf::from(d),
        None => temp_dir("fig-paper"),
    };
    let start = Instant::now();
    let written = write_figures(&rec, &dir).unwrap();
    let elapsed = start.elapsed();
    check_figure_files(&dir, &written);
    let gif = std::fs::metadata(dir.join("arm.gif")).unwrap().len();
    println!(
        "write_figures: {:.3} s for {} samples; arm.gif {:.2} MB; into {}",
        elapsed.as_secs_f64(),
        rec.len(),
        gif as f64 / 1e6,
        dir.display()
    );
    println!("{}", rec.summarize(0.01, 0.1));
    if keep.is_none() {
        std::fs::remove_dir_all(&dir).ok();
    }
    assert!(gif < 3_000_000, "arm.gif is {gif} bytes");
    if !cfg!(debug_assertions) {
        assert!(elapsed.as_secs_f64() < 3.0, "{elapsed:?}");
    }
}
