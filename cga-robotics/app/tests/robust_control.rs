//! The robust super-twisting variant and the effort limits: the sweep draws that diverge
//! with the paper's controller stay bounded, no torque passes a limit, the integral state
//! does not wind up against one, the nominal paper scenario is tracked by every controller.

use cga_arm::sweep::{draw_config, sweep_draws, SweepOptions};
use cga_robotics::control::{
    pose_singular_value, Controller, Reference, RobustGains, RobustSuperTwisting,
};
use cga_robotics::model::Model;
use cga_robotics::record::RunRecord;
use cga_robotics::scenario::{ControllerKind, Scenario, ScenarioConfig};

/// The largest `e_pos` (cm) at `t ≥ 2 s`.
fn max_pos_after_2s(rec: &RunRecord) -> f64 {
    rec.t
        .iter()
        .zip(&rec.e_pos)
        .filter(|(t, _)| **t >= 2.0)
        .map(|(_, e)| *e)
        .fold(0.0, f64::max)
}

fn peak_tau(rec: &RunRecord) -> f64 {
    rec.tau
        .iter()
        .flatten()
        .fold(0.0_f64, |m, t| m.max(t.abs()))
}

/// Draw `run` of `cga-arm sweep`'s default distribution and seed, `duration` s long.
fn sweep_scenario(run: usize, duration: f64, f: impl FnOnce(&mut ScenarioConfig)) -> Scenario {
    let opts = SweepOptions {
        runs: run + 1,
        duration,
        ..SweepOptions::default()
    };
    let d = &sweep_draws(&opts, 5)[run];
    let mut c = draw_config(&opts, d);
    f(&mut c);
    let mut s = Scenario::new(c).unwrap();
    s.set_record_skeleton(false);
    s
}

#[test]
fn the_diverging_sweep_runs_stay_bounded_with_the_robust_controller_and_limits() {
    for run in [143, 498] {
        // The paper's controller without limits diverges on these draws (the runs) …
        let free = sweep_scenario(run, 2.0, |c| c.saturation.model_effort = false);
        let rec = free.run_with(ControllerKind::SuperTwisting);
        let why = rec.stopped.as_deref().unwrap_or("completed");
        assert!(why.contains("max_joint_rate"), "run {run}: {why}");
        // … the robust variant with the arm's 10 N·m limits tracks them.
        let s = sweep_scenario(run, 4.0, |_| {});
        assert_eq!(s.effort_limits(), [10.0; 5]);
        let rec = s.run_with(ControllerKind::RobustSuperTwisting);
        assert_eq!(rec.stopped, None, "run {run}");
        let qd_peak = rec.qd.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(qd_peak < 20.0, "run {run}: joint rate {qd_peak} rad/s");
        assert!(peak_tau(&rec) <= 10.0, "run {run}");
        let e = max_pos_after_2s(&rec);
        assert!(e < 0.2, "run {run}: {e} cm after 2 s");
    }
}

#[test]
fn no_controller_passes_an_effort_limit_and_the_record_says_when() {
    let limits = [0.4, 0.3, 0.3, 0.2, 0.1];
    for kind in ControllerKind::ALL {
        // the paper scenario's start asks for about 1.3 N·m on joint 1 at t = 0
        let s = Scenario::new(ScenarioConfig {
            duration: 1.0,
            controller: kind,
            saturation: cga_robotics::scenario::SaturationConfig {
                torque_limit: limits.to_vec(),
                model_effort: true,
            },
            ..ScenarioConfig::default()
        })
        .unwrap();
        let rec = s.run();
        assert_eq!(rec.effort_limits.as_deref(), Some(&limits[..]), "{kind}");
        let mut at_limit = [0usize; 5];
        for (k, tau) in rec.tau.iter().enumerate() {
            for j in 0..5 {
                assert!(
                    tau[j].abs() <= limits[j],
                    "{kind}: joint {} at sample {k}",
                    j + 1
                );
                if tau[j].abs() == limits[j] && k + 1 < rec.len() {
                    at_limit[j] += 1;
                }
            }
        }
        assert!(at_limit[0] > 0, "{kind}: joint 1 never at its limit");
        // the spans add up to the samples at the limit, one control period each
        let sum = s.summarize(&rec);
        for (j, (&time, &count)) in sum.saturated_time.iter().zip(&at_limit).enumerate() {
            let expected = count as f64 * 1e-3;
            assert!(
                (time - expected).abs() < 1e-9,
                "{kind}: joint {}: {time} s, {count} samples",
                j + 1
            );
        }
        let first = rec.saturation.first().expect("a span");
        assert_eq!(first.start, 0.0, "{kind}");
        assert!(rec.saturation.windows(2).all(|w| w[0].start <= w[1].start));
        assert!(sum.to_string().contains("effort limits"), "{kind}");
    }
}

#[test]
fn the_integral_state_does_not_wind_up_against_a_limit() {
    for kind in [
        ControllerKind::SuperTwisting,
        ControllerKind::RobustSuperTwisting,
    ] {
        let s = Scenario::new(ScenarioConfig {
            duration: 1.0,
            controller: kind,
            saturation: cga_robotics::scenario::SaturationConfig {
                torque_limit: vec![0.3],
                model_effort: true,
            },
            ..ScenarioConfig::default()
        })
        .unwrap();
        let rec = s.run();
        let mut checked = 0;
        for k in 1..rec.len() {
            for j in 0..5 {
                let dmu = rec.mu[k][j] - rec.mu[k - 1][j];
                if rec.tau[k][j] == 0.3 {
                    assert!(dmu <= 0.0, "{kind}: μ{} rose at the upper limit", j + 1);
                    checked += 1;
                } else if rec.tau[k][j] == -0.3 {
                    assert!(dmu >= 0.0, "{kind}: μ{} fell at the lower limit", j + 1);
                    checked += 1;
                }
            }
        }
        assert!(checked > 10, "{kind}: {checked} saturated samples");
    }
}

#[test]
fn every_controller_tracks_the_nominal_paper_scenario() {
    for kind in ControllerKind::ALL {
        let s = Scenario::new(ScenarioConfig {
            duration: 4.0,
            controller: kind,
            ..ScenarioConfig::default()
        })
        .unwrap();
        let rec = s.run();
        assert_eq!(rec.stopped, None, "{kind}");
        let e = max_pos_after_2s(&rec);
        assert!(e < 0.01, "{kind}: {e} cm after 2 s");
        // well inside the arm's limits: the limits change nothing here
        assert!(rec.saturation.is_empty(), "{kind}");
    }
}

#[test]
fn the_paper_controller_is_unchanged_by_limits_it_never_reaches() {
    let with = Scenario::new(ScenarioConfig {
        duration: 1.0,
        ..ScenarioConfig::default()
    })
    .unwrap();
    let mut c = with.config().clone();
    c.saturation.model_effort = false;
    let without = Scenario::new(c).unwrap();
    let (a, b) = (with.run(), without.run());
    assert_eq!(a.tau, b.tau);
    assert_eq!(a.mu, b.mu);
    assert_eq!(a.effort_limits, Some(vec![10.0; 5]));
    assert_eq!(b.effort_limits, None);
}

#[test]
fn the_robust_controller_damps_at_the_wrist_singularity() {
    let model = Model::paper_arm();
    let gains = RobustGains::default();
    let mut c = RobustSuperTwisting::new(&model, gains.clone(), Reference::paper());
    // q5 = 0 is a rank drop of the pose Jacobian (the diagnosis in docs/model.md)
    let regular = [0.19, 1.34, 0.25, 1.45, 1.0];
    let singular = [0.19, 1.34, 0.25, 1.45, 0.0];
    c.step(0.0, &regular, &[0.0; 5], 1e-3);
    let (sigma_regular, damping_regular) = (c.conditioning(), c.damping());
    c.step(0.0, &singular, &[0.0; 5], 1e-3);
    assert!(sigma_regular > gains.sigma_threshold, "{sigma_regular}");
    assert_eq!(damping_regular, gains.lambda);
    assert!(c.conditioning() < 1e-6, "{}", c.conditioning());
    assert!((c.damping() - gains.lambda.hypot(gains.lambda_max)).abs() < 1e-9);
    assert!(c
        .x3_ref()
        .iter()
        .all(|v| v.abs() <= gains.max_rate * (1.0 + 1e-12)));
    // the singular value against nalgebra's SVD
    let mut data = model.data();
    cga_robotics::forward_kinematics::forward_kinematics(&model, &mut data, &regular);
    cga_robotics::jacobian::jacobians_from_kinematics(&model, &mut data);
    cga_robotics::jacobian::pose_jacobian(&mut data, 100.0);
    let j = data.pose_jacobian().clone();
    let svd = j.clone().svd(false, false);
    let smallest = svd
        .singular_values
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let z = data.tool_z_axis();
    let ours = pose_singular_value(&j, &[z.x, z.y, z.z]);
    assert!(
        (ours - smallest).abs() < 1e-9 * svd.singular_values.max(),
        "{ours} {smallest}"
    );
}

#[test]
fn bad_effort_limits_are_refused_naming_the_joint() {
    let model = Model::paper_arm();
    let mut c = RobustSuperTwisting::new(&model, RobustGains::default(), Reference::paper());
    let e = c.set_effort_limits(&[1.0; 4]).unwrap_err();
    assert!(e.to_string().contains("4 entries for 5 joints"), "{e}");
    let e = c
        .set_effort_limits(&[1.0, 1.0, -2.0, 1.0, 1.0])
        .unwrap_err();
    assert!(e.to_string().contains("joint 3"), "{e}");
    assert!(c
        .set_effort_limits(&[1.0, 1.0, f64::NAN, 1.0, 1.0])
        .is_err());
    assert_eq!(c.effort_limits(), [f64::INFINITY; 5]);
    c.set_effort_limits(&[1.0, 2.0, 3.0, f64::INFINITY, 5.0])
        .unwrap();
    assert_eq!(c.effort_limits(), [1.0, 2.0, 3.0, f64::INFINITY, 5.0]);
}
