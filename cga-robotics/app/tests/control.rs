//! The pose controllers and the closed-loop simulation: what the paper's scenario must show
//! (shortened runs), robustness, no allocation per controller step, divergence detection,
//! the configuration's round trip and errors, and the CSV against forward kinematics.

use std::cell::Cell;
use std::path::PathBuf;

use cga_arm::outputs::write_outputs;
use cga_robotics::chain::Chain;
use cga_robotics::control::{
    angle_deg, pose_ik, ComputedTorquePd, Controller, PdGains, Reference, SuperTwistingController,
    SuperTwistingGains, PAPER_IK_SEED_DEG,
};
use cga_robotics::forward_kinematics::forward_kinematics;
use cga_robotics::model::{Data, Model};
use cga_robotics::record::{RunRecord, Sample};
use cga_robotics::scenario::{ConfigError, ControllerKind, RobotSpec, Scenario, ScenarioConfig};
use cga_robotics::simulation::{simulate, DisturbanceKind, SimulationOptions};
use nalgebra::Vector3;

// ---------------------------------------------------------------------------------------------
// A counting allocator (per thread: the other tests run concurrently)
// ---------------------------------------------------------------------------------------------

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl std::alloc::GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: std::alloc::Layout) -> *mut u8 {
        count();
        std::alloc::System.alloc(l)
    }
    unsafe fn alloc_zeroed(&self, l: std::alloc::Layout) -> *mut u8 {
        count();
        std::alloc::System.alloc_zeroed(l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: std::alloc::Layout, n: usize) -> *mut u8 {
        count();
        std::alloc::System.realloc(p, l, n)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: std::alloc::Layout) {
        std::alloc::System.dealloc(p, l)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCS.with(|c| c.get())
}

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

fn temp_dir(tag: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let d = std::env::temp_dir().join(format!("cga-control-{tag}-{}-{nanos}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Max of `e_pos` and `e_ang` over `t ∈ [from, to]`.
fn max_errors(rec: &RunRecord, from: f64, to: f64) -> (f64, f64) {
    let mut m = (0.0_f64, 0.0_f64);
    for k in 0..rec.len() {
        if rec.t[k] >= from - 1e-9 && rec.t[k] <= to + 1e-9 {
            assert!(rec.e_pos[k].is_finite() && rec.e_ang[k].is_finite());
            m.0 = m.0.max(rec.e_pos[k]);
            m.1 = m.1.max(rec.e_ang[k]);
        }
    }
    m
}

fn scenario(f: impl FnOnce(&mut ScenarioConfig)) -> Scenario {
    let mut c = ScenarioConfig::default();
    f(&mut c);
    Scenario::new(c).expect("a valid scenario")
}

fn robust(c: &mut ScenarioConfig) {
    c.mismatch.mass_scale = 1.3;
    c.mismatch.inertia_scale = 1.3;
    c.disturbance.kind = DisturbanceKind::Acceleration;
    c.disturbance.amplitude = 5.0;
    c.disturbance.frequency = 3.0;
}

// ---------------------------------------------------------------------------------------------
// The paper's scenario
// ---------------------------------------------------------------------------------------------

#[test]
fn start_is_the_ik_solution_plus_the_offset() {
    let s = Scenario::new(ScenarioConfig::default()).unwrap();
    let expected = [10.731, 76.967, 14.432, 83.152, 57.027];
    for (q, e) in s.q0().iter().zip(expected) {
        assert!((q.to_degrees() - e).abs() < 1e-3, "{:?}", s.q0());
    }
    // The exact IK from docs/model.md's seed.
    let model = Model::paper_arm();
    let seed: Vec<f64> = PAPER_IK_SEED_DEG.iter().map(|d| d.to_radians()).collect();
    let target: [f64; 6] = Reference::paper().eval(0.0).x.into();
    let q = pose_ik(&model, &target, &seed).unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q);
    let x = data.tool_position() * 100.0;
    assert!((x - Vector3::new(7.0, 24.0, 14.0)).norm() < 1e-9);
    let z = data.tool_z_axis();
    assert!(angle_deg(&z, &Vector3::new(0.0, 1.0, -1.0)) < 1e-7);
    // 12.2 cm and 33.6° off at the start
    let rec = s.run_with(ControllerKind::SuperTwisting);
    assert!((rec.e_pos[0] - 12.2).abs() < 0.1, "{}", rec.e_pos[0]);
    assert!((rec.e_ang[0] - 33.6).abs() < 0.1, "{}", rec.e_ang[0]);
}

#[test]
fn super_twisting_tracks_the_paper_reference() {
    let s = scenario(|c| c.duration = 4.0);
    let rec = s.run();
    assert!(rec.stopped.is_none(), "{:?}", rec.stopped);
    assert_eq!(rec.len(), 4001);
    let (p, a) = max_errors(&rec, 2.0, 4.0);
    assert!(p < 0.02, "position error after 2 s: {p} cm");
    assert!(a < 0.03, "orientation error after 2 s: {a}°");
    let sum = s.summarize(&rec);
    assert!(!sum.left_limits());
    assert_eq!(sum.limit_violations.as_ref().map(Vec::len), Some(0));
    assert!(sum.peak_tau_overall < 2.0, "{}", sum.peak_tau_overall);
}

#[test]
fn computed_torque_tracks_the_paper_reference() {
    let s = scenario(|c| {
        c.duration = 3.0;
        c.controller = ControllerKind::ComputedTorque;
    });
    let rec = s.run();
    let (p, a) = max_errors(&rec, 2.0, 3.0);
    assert!(p < 0.02 && a < 0.03, "{p} cm, {a}°");
}

#[test]
fn robust_to_mass_mismatch_and_disturbance() {
    // Paper gains, plant ×1.3, 5 sin(3t) rad/s² on every joint: < 0.15 cm for t ≥ 5 s.
    let s = scenario(|c| {
        robust(c);
        c.duration = 6.5;
    });
    let rec = s.run();
    assert!(rec.stopped.is_none());
    let (p, _) = max_errors(&rec, 5.0, 6.5);
    assert!(p < 0.15, "Σ = 6: {p} cm");
    // Σ = 20 rejects the disturbance's rate (15 rad/s³) better.
    let s20 = scenario(|c| {
        robust(c);
        c.duration = 6.5;
        c.super_twisting.big_sigma = 20.0;
    });
    let (p20, _) = max_errors(&s20.run(), 5.0, 6.5);
    assert!(p20 < p, "Σ = 20: {p20} cm, Σ = 6: {p} cm");
}

// ---------------------------------------------------------------------------------------------
// The controller as a plain type
// ---------------------------------------------------------------------------------------------

fn no_alloc_steps(c: &mut dyn Controller) {
    let q0 = [0.19, 1.34, 0.25, 1.45, 1.0];
    let qd = [0.1, -0.2, 0.3, -0.1, 0.2];
    c.step(0.0, &q0, &qd, 1e-3); // warm-up (libm, lazy statics)
                                 // the counter sees this thread's allocations
    let probe = allocations();
    let v = std::hint::black_box(vec![1.0_f64; 3]);
    assert_eq!(allocations(), probe + 1, "{v:?}");
    let before = allocations();
    let mut sum = 0.0;
    for k in 0..200 {
        let mut q = q0;
        q[k % 5] += 1e-3 * k as f64;
        sum += c.step(k as f64 * 1e-3, &q, &qd, 1e-3)[0];
        sum += c.info().e_pos_cm + c.sliding_variable()[1] + c.integral_state()[2];
    }
    let after = allocations();
    assert!(sum.is_finite());
    assert_eq!(after - before, 0, "{} allocated during 200 steps", c.name());
}

#[test]
fn controller_steps_do_not_allocate() {
    let model = Model::paper_arm();
    let mut st =
        SuperTwistingController::new(&model, SuperTwistingGains::default(), Reference::paper());
    no_alloc_steps(&mut st);
    let mut pd = ComputedTorquePd::new(&model, PdGains::default(), Reference::paper());
    no_alloc_steps(&mut pd);
    let mut robust = cga_robotics::control::RobustSuperTwisting::new(
        &model,
        cga_robotics::control::RobustGains::default(),
        Reference::paper(),
    );
    robust.set_effort_limits(&[10.0; 5]).unwrap();
    no_alloc_steps(&mut robust);
}

#[test]
fn controller_internals_are_exposed() {
    let model = Model::paper_arm();
    let mut c =
        SuperTwistingController::new(&model, SuperTwistingGains::default(), Reference::paper());
    let s = Scenario::new(ScenarioConfig::default()).unwrap();
    let tau = c.step(0.0, s.q0(), &[0.0; 5], 1e-3).to_vec();
    let info = *c.info();
    assert!((info.e_pos_cm - 12.2).abs() < 0.1);
    assert_eq!(info.pose_ref[..3], [7.0, 24.0, 14.0]);
    // s = q̇ − x3,ref with q̇ = 0; μ after one step is −Σ sign(s) dt
    for (s, x) in c.sliding_variable().iter().zip(c.x3_ref()) {
        assert_eq!(*s, -x);
    }
    for (m, s) in c.integral_state().iter().zip(c.sliding_variable()) {
        assert!((m + 6.0 * s.signum() * 1e-3).abs() < 1e-15);
    }
    assert_eq!(c.torques(), &tau[..]);
    c.reset();
    assert!(c.integral_state().iter().all(|&m| m == 0.0));
}

// ---------------------------------------------------------------------------------------------
// Simulation features
// ---------------------------------------------------------------------------------------------

#[test]
fn divergence_is_detected_and_the_record_kept() {
    let s = scenario(|c| {
        c.duration = 2.0;
        c.saturation.model_effort = false;
        c.super_twisting.sigma = 1e9;
        c.super_twisting.k1 = vec![1e6; 6];
    });
    let rec = s.run();
    let why = rec.stopped.as_deref().expect("the run must stop");
    assert!(
        why.contains("diverged") || why.contains("non-finite") || why.contains("failed"),
        "{why}"
    );
    assert!(rec.len() < 2001 && !rec.is_empty());
    rec.validate().unwrap();
    for k in 0..rec.len() {
        assert!(rec.q[k]
            .iter()
            .chain(&rec.qd[k])
            .chain(&rec.tau[k])
            .all(|x| x.is_finite()));
        assert!(rec.e_pos[k].is_finite());
    }
    let sum = s.summarize(&rec);
    assert_eq!(sum.stopped.as_deref(), Some(why));
    assert!(sum.to_string().contains("STOPPED EARLY"));
}

#[test]
fn torque_saturation_and_noise() {
    let s = scenario(|c| {
        c.duration = 0.5;
        c.saturation.torque_limit = vec![0.3];
        c.noise.q_std = 1e-4;
        c.noise.qd_std = 1e-3;
    });
    let seed = s.config().seed.expect("a seed is drawn when noise is on");
    let a = s.run();
    assert!(a.tau.iter().flatten().all(|t| t.abs() <= 0.3));
    assert!(a.tau.iter().flatten().any(|t| t.abs() == 0.3));
    // The same seed repeats the run exactly; another one does not.
    let b = Scenario::new(s.config().clone()).unwrap().run();
    assert_eq!(a, b);
    let mut other = s.config().clone();
    other.seed = Some(seed ^ 1);
    assert_ne!(a.q, Scenario::new(other).unwrap().run().q);
}

#[test]
fn plant_substeps_and_euler_agree_with_the_default() {
    let base = scenario(|c| c.duration = 1.0).run();
    let fine = scenario(|c| {
        c.duration = 1.0;
        c.plant_step = 2.5e-4;
    })
    .run();
    assert_eq!(base.len(), fine.len());
    let d = base
        .q
        .last()
        .unwrap()
        .iter()
        .zip(fine.q.last().unwrap())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(d < 1e-6, "RK4 1 ms vs 0.25 ms: {d}");
    let euler = scenario(|c| {
        c.duration = 1.0;
        c.integrator = cga_robotics::simulation::Integrator::Euler;
        c.plant_step = 2.5e-4;
    })
    .run();
    assert!(euler.e_pos.last().unwrap() < &0.2);
}

#[test]
fn joint_limits_are_reported() {
    let mut chain = Chain::paper_arm();
    for j in &mut chain.joints {
        let l = j.limits.as_mut().unwrap();
        l.lower = -1.0;
        l.upper = 1.0;
    }
    let model = Model::from_chain(&chain, Vector3::new(0.0, -9.81, 0.0)).unwrap();
    let s = Scenario::new(ScenarioConfig::default()).unwrap();
    let mut c =
        SuperTwistingController::new(&model, SuperTwistingGains::default(), Reference::paper());
    let opts = SimulationOptions {
        duration: 0.2,
        record_skeleton: false,
        ..SimulationOptions::default()
    };
    let rec = simulate(&model, &mut c, s.q0(), s.qd0(), &opts).unwrap();
    assert_eq!(rec.limits.as_ref().unwrap()[1], (-1.0, 1.0));
    let sum = rec.summarize(0.02, 0.03);
    assert!(sum.left_limits());
    assert!(sum.to_string().contains("LEFT"), "{sum}");
}

#[test]
fn simulate_rejects_bad_arguments() {
    let model = Model::paper_arm();
    let mut c =
        SuperTwistingController::new(&model, SuperTwistingGains::default(), Reference::paper());
    let q0 = [0.2, 1.3, 0.25, 1.45, 1.0];
    let bad = |o: SimulationOptions| simulate(&model, &mut c.clone(), &q0, &[0.0; 5], &o);
    let e = bad(SimulationOptions {
        plant_step: 2e-3,
        ..Default::default()
    })
    .unwrap_err();
    assert!(e.to_string().contains("plant_step"), "{e}");
    let e = bad(SimulationOptions {
        duration: -1.0,
        ..Default::default()
    })
    .unwrap_err();
    assert!(e.to_string().contains("duration"), "{e}");
    let e = simulate(&model, &mut c, &q0[..4], &[0.0; 5], &Default::default()).unwrap_err();
    assert!(e.to_string().contains("q0"), "{e}");
}

// ---------------------------------------------------------------------------------------------
// Outputs and configuration
// ---------------------------------------------------------------------------------------------

#[test]
fn csv_errors_agree_with_forward_kinematics() {
    let s = scenario(|c| c.duration = 1.0);
    let rec = s.run();
    let dir = temp_dir("csv");
    let out = write_outputs(&dir, &s, &rec, false).unwrap();
    for f in ["run.csv", "config.toml", "summary.txt", "summary.json"] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    assert!(out.summary.after_2s.is_none());
    let back = RunRecord::read_csv(dir.join("run.csv")).unwrap();
    assert_eq!(back.len(), rec.len());
    let model = Model::paper_arm();
    let mut data = Data::new(&model);
    let r = Reference::paper();
    for k in (0..back.len()).step_by(37) {
        let Sample {
            t,
            q,
            pos,
            dir: d,
            pos_ref,
            dir_ref,
            e_pos,
            e_ang,
            ..
        } = back.sample(k).unwrap();
        forward_kinematics(&model, &mut data, &q);
        let x = data.tool_position() * 100.0;
        let z = data.tool_z_axis();
        let rx = r.eval(t).x;
        assert!((x - Vector3::from(pos)).norm() < 1e-12);
        assert!((z - Vector3::from(d)).norm() < 1e-12);
        assert!((Vector3::from(pos_ref) - rx.fixed_rows::<3>(0)).norm() < 1e-12);
        assert!((Vector3::from(dir_ref) - rx.fixed_rows::<3>(3)).norm() < 1e-12);
        let ep = (x - rx.fixed_rows::<3>(0)).norm();
        let ea = angle_deg(&z, &Vector3::new(0.0, 1.0, -1.0));
        assert!(
            (ep - e_pos).abs() < 1e-10 * (1.0 + ep),
            "t = {t}: {ep} vs {e_pos}"
        );
        assert!(
            (ea - e_ang).abs() < 1e-9 * (1.0 + ea),
            "t = {t}: {ea} vs {e_ang}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn config_round_trip() {
    let dir = temp_dir("roundtrip");
    // the default, resolved
    let s = Scenario::new(ScenarioConfig::default()).unwrap();
    let path = dir.join("config.toml");
    s.config().write(&path, "a header\nin two lines").unwrap();
    let back = ScenarioConfig::from_file(&path).unwrap();
    assert_eq!(&back, s.config());
    assert_eq!(Scenario::new(back).unwrap().config(), s.config());
    // a URDF robot with noise: the drawn seed and the absolute URDF path are written back
    let urdf = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/data/paper_arm.urdf");
    let mut c = ScenarioConfig {
        robot: RobotSpec::Urdf {
            urdf: urdf.clone(),
            tool: "tool".into(),
            gravity: Some(vec![0.0, -9.81, 0.0]),
            lock: Default::default(),
            lock_others: false,
        },
        duration: 0.05,
        controller: ControllerKind::ComputedTorque,
        ..ScenarioConfig::default()
    };
    c.noise.q_std = 1e-5;
    c.saturation.torque_limit = vec![1.0, 1.0, 0.5, 0.5, 0.1];
    c.disturbance.kind = DisturbanceKind::Torque;
    c.disturbance.amplitude = 0.01;
    let s = Scenario::new(c).unwrap();
    assert!(s.config().seed.is_some());
    s.config().write(&path, "").unwrap();
    let back = ScenarioConfig::from_file(&path).unwrap();
    assert_eq!(&back, s.config());
    let again = Scenario::new(back).unwrap();
    assert_eq!(again.q0(), s.q0());
    assert_eq!(again.run(), s.run());
    let _ = std::fs::remove_dir_all(&dir);
}

fn parse_err(text: &str) -> String {
    let e = ScenarioConfig::from_toml_str(text)
        .and_then(Scenario::new)
        .expect_err(text);
    e.to_string()
}

#[test]
fn bad_configurations_name_the_field() {
    let cases: [(&str, &[&str]); 14] = [
        (
            "durration = 3.0",
            &["durration", "duration", "control_period"],
        ),
        (
            "[super_twisting]\nsigmaa = 1.0",
            &["sigmaa", "big_sigma", "lambda"],
        ),
        (
            "[super_twisting]\nk1 = [1.0, 2.0]",
            &["super_twisting.k1", "6", "2"],
        ),
        ("duration = -1.0", &["duration"]),
        ("duration = nan", &["duration"]),
        ("plant_step = 0.002", &["plant_step", "control_period"]),
        (
            "controller = \"pid\"",
            &["pid", "super-twisting", "computed-torque"],
        ),
        ("robot = \"puma\"", &["puma", "paper-arm"]),
        (
            "robot = { urdf = \"x.urdf\", tol = \"t\" }",
            &["tol", "tool"],
        ),
        (
            "[reference]\ndirection = [0.0, 0.0, 0.0]",
            &["reference.direction"],
        ),
        (
            "[initial]\noffset = [0.1, 0.2]",
            &["initial.offset", "5", "2"],
        ),
        (
            "[saturation]\ntorque_limit = [1.0, 2.0]",
            &["saturation.torque_limit"],
        ),
        (
            "[disturbance]\nkind = \"force\"",
            &["force", "acceleration", "torque"],
        ),
        ("[mismatch]\nmass_scale = -1.3", &["mismatch.mass_scale"]),
    ];
    for (text, needles) in cases {
        let msg = parse_err(text);
        for n in needles {
            assert!(
                msg.contains(n),
                "`{n}` missing from the error for `{text}`: {msg}"
            );
        }
    }
    // a missing URDF file names the robot field
    let msg = parse_err("robot = { urdf = \"/nonexistent/arm.urdf\", tool = \"tool\" }");
    assert!(msg.contains("robot"), "{msg}");
    // typed errors
    assert!(matches!(
        ScenarioConfig::from_toml_str("[super_twisting]\nk1 = [1.0]")
            .and_then(Scenario::new)
            .unwrap_err(),
        ConfigError::Length { .. }
    ));
}

#[test]
fn sweep_is_deterministic_and_covers_every_controller() {
    use cga_arm::sweep::{run_sweep, sweep_draws, sweep_table, SweepOptions};
    let opts = SweepOptions {
        runs: 2,
        duration: 2.2,
        seed: 5,
        ..SweepOptions::default()
    };
    let d = sweep_draws(&opts, 5);
    assert_eq!(d, sweep_draws(&opts, 5));
    assert!(d.iter().all(|d| (0.7..1.3).contains(&d.mass_scale)
        && (0.0..5.0).contains(&d.disturbance_amplitude)
        && d.offset.iter().all(|o| o.abs() <= 0.3)));
    assert_ne!(d[0], d[1]);
    let count = std::sync::atomic::AtomicUsize::new(0);
    let tick = || {
        count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    };
    let a = run_sweep(&opts, &tick).unwrap();
    assert_eq!(count.into_inner(), 6);
    assert_eq!(a.len(), 6);
    assert_eq!(a[0].controller, ControllerKind::SuperTwisting);
    assert_eq!(a[1].controller, ControllerKind::ComputedTorque);
    assert_eq!(a[2].controller, ControllerKind::RobustSuperTwisting);
    assert!(a
        .iter()
        .all(|r| r.tau_total_variation.len() == 5
            && r.tau_total_variation.iter().all(|tv| *tv > 0.0)));
    assert!(a.iter().all(|r| !r.diverged && r.max_pos_cm.is_finite()));
    assert_eq!(a, run_sweep(&opts, &|| {}).unwrap());
    let table = sweep_table(&a);
    assert!(table.contains("super-twisting") && table.contains("computed-torque"));
    assert!(table.contains("robust-super-twisting") && table.contains("total variation"));
    // a subset of the controllers, in the order given
    let only = SweepOptions {
        controllers: vec![ControllerKind::RobustSuperTwisting],
        ..opts.clone()
    };
    let b = run_sweep(&only, &|| {}).unwrap();
    assert_eq!(b.len(), 2);
    assert_eq!(b[0], a[2]);
}

#[test]
fn sweep_csv_round_trips_at_full_precision_and_checks_its_header() {
    use cga_arm::sweep::{read_sweep_csv, write_sweep_csv, SweepDraw, SweepError, SweepRow};
    let dir = temp_dir("sweep-csv");
    let row = |run: usize, controller, x: f64, stopped: Option<&str>| SweepRow {
        draw: SweepDraw {
            run,
            mass_scale: 1.0 / 3.0,
            inertia_scale: x,
            disturbance_amplitude: 1e-300,
            disturbance_phase: std::f64::consts::PI,
            offset: vec![0.1, -x, 2.0_f64.sqrt(), 5e-324, -0.0],
        },
        controller,
        rms_pos_cm: x * 7.0,
        max_pos_cm: 1e300,
        rms_ang_deg: 0.1 + 0.2,
        max_ang_deg: x / 11.0,
        peak_tau: 123_456.789_012_345_67,
        tau_total_variation: vec![x, 1e-7, 3.0, 0.0, 1.0 / 7.0],
        saturated_time: x * 1e-3,
        diverged: stopped.is_some(),
        stopped: stopped.map(str::to_owned),
    };
    let rows = vec![
        row(0, ControllerKind::SuperTwisting, 0.7123456789012345, None),
        row(
            0,
            ControllerKind::ComputedTorque,
            1.2999999999999998,
            Some("diverged at t = 1 s: joint 2, \"rate\" 3e2"),
        ),
        row(1, ControllerKind::RobustSuperTwisting, 0.25, None),
    ];
    let path = dir.join("sweep.csv");
    write_sweep_csv(&path, &rows).unwrap();
    // Written through a temporary file beside it, renamed when complete: nothing else left.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["sweep.csv"]);
    assert_eq!(read_sweep_csv(&path).unwrap(), rows);
    // a wrong header is refused on line 1, naming the file
    std::fs::write(&path, "run,controller,mass\n0,super-twisting,1\n").unwrap();
    let e = read_sweep_csv(&path).unwrap_err();
    assert!(matches!(e, SweepError::Parse { line: 1, .. }), "{e}");
    assert!(e.to_string().contains("sweep.csv"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
