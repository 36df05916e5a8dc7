//! Replays draws of `cga-arm sweep` (the default distribution and seed) with the paper's
//! super-twisting controller and prints, per control step, what the diagnosis in
//! `docs/model.md` looks at: the smallest singular value of the pose Jacobian, the virtual
//! control `x3,ref = q̇ − s`, the sliding variable, the integral state and the torque.
//!
//! ```text
//! cargo run --release -p cga-robotics --example diverging_runs -- 143 498 > runs.csv
//! cargo run --release -p cga-robotics --example diverging_runs -- --around 143 > fine.csv
//! ```
//!
//! `--around RUN` is the finer sweep: the draw's start offset scaled by 0.80–1.20 and the
//! plant's mass scale moved by ±0.1, one run per pair, a row each (diverged, peak torque,
//! smallest σ_min of the pose Jacobian over the run).

use cga_robotics::chain::Chain;
use cga_robotics::control::{
    pose_ik, Controller, Reference, SuperTwistingController, SuperTwistingGains, PAPER_IK_SEED_DEG,
    POSITION_SCALE,
};
use cga_robotics::forward_kinematics::forward_kinematics;
use cga_robotics::jacobian::{jacobians_from_kinematics, pose_jacobian};
use cga_robotics::model::{Data, Model, STANDARD_GRAVITY};
use cga_robotics::record::RunRecord;
use cga_robotics::rng::Rng;
use cga_robotics::simulation::{
    scaled_model, simulate, Disturbance, DisturbanceKind, SimulationOptions,
};
use nalgebra::Vector3;

/// One draw of the sweep's default distribution (`sweep_draws` with seed 1).
struct Draw {
    mass: f64,
    inertia: f64,
    amplitude: f64,
    phase: f64,
    offset: Vec<f64>,
}

fn draw(seed: u64, run: usize, n: usize) -> Draw {
    let mut rng = Rng::stream(seed, run as u64);
    Draw {
        mass: rng.uniform_in(0.7, 1.3),
        inertia: rng.uniform_in(0.7, 1.3),
        amplitude: rng.uniform_in(0.0, 5.0),
        phase: rng.uniform_in(0.0, std::f64::consts::TAU),
        offset: (0..n).map(|_| rng.uniform_in(-0.3, 0.3)).collect(),
    }
}

fn run(model: &Model, d: &Draw) -> RunRecord {
    let g = Vector3::new(0.0, -STANDARD_GRAVITY, 0.0);
    let plant = scaled_model(&Chain::paper_arm(), g, d.mass, d.inertia).expect("plant");
    let reference = Reference::paper();
    let seed: Vec<f64> = PAPER_IK_SEED_DEG.iter().map(|x| x.to_radians()).collect();
    let target: [f64; 6] = reference.eval(0.0).x.into();
    let mut q0 = pose_ik(model, &target, &seed).expect("ik");
    for (q, o) in q0.iter_mut().zip(&d.offset) {
        *q += o;
    }
    let mut c = SuperTwistingController::new(model, SuperTwistingGains::default(), reference);
    let opts = SimulationOptions {
        duration: 10.0,
        disturbance: Disturbance {
            kind: DisturbanceKind::Acceleration,
            amplitude: d.amplitude,
            frequency: 3.0,
            phase: d.phase,
        },
        record_skeleton: false,
        ..SimulationOptions::default()
    };
    let n = model.nq();
    simulate(
        &plant,
        &mut c as &mut dyn Controller,
        &q0,
        &vec![0.0; n],
        &opts,
    )
    .expect("run")
}

/// The singular values of the pose Jacobian (cm rows) at `q`, descending.
fn singular_values(model: &Model, data: &mut Data, q: &[f64]) -> Vec<f64> {
    forward_kinematics(model, data, q);
    jacobians_from_kinematics(model, data);
    pose_jacobian(data, POSITION_SCALE);
    let mut s: Vec<f64> = data
        .pose_jacobian()
        .clone()
        .svd(false, false)
        .singular_values
        .iter()
        .copied()
        .collect();
    s.sort_by(|a, b| b.total_cmp(a));
    s
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let model = Model::paper_arm();
    let n = model.nq();
    let mut data = Data::new(&model);
    if args.first().map(String::as_str) == Some("--around") {
        let run_index: usize = args.get(1).and_then(|s| s.parse().ok()).expect("RUN");
        let base = draw(1, run_index, n);
        println!("offset_scale,mass_scale,diverged,stop_time,peak_tau,min_sigma5,min_sigma4");
        for i in 0..=8 {
            let k = 0.8 + 0.05 * i as f64;
            for j in 0..=8 {
                let m = base.mass - 0.1 + 0.025 * j as f64;
                let d = Draw {
                    mass: m,
                    offset: base.offset.iter().map(|o| o * k).collect(),
                    inertia: base.inertia,
                    amplitude: base.amplitude,
                    phase: base.phase,
                };
                let rec = run(&model, &d);
                let (mut s5, mut s4) = (f64::INFINITY, f64::INFINITY);
                for q in &rec.q {
                    let s = singular_values(&model, &mut data, q);
                    s5 = s5.min(s[4]);
                    s4 = s4.min(s[3]);
                }
                let peak = rec.tau.iter().map(inf_norm).fold(0.0, f64::max);
                println!(
                    "{k:.3},{m:.4},{},{},{peak:.4e},{s5:.4e},{s4:.4e}",
                    rec.stopped.is_some(),
                    rec.t.last().copied().unwrap_or(0.0)
                );
            }
        }
        return;
    }
    println!(
        "run,mass_scale,inertia_scale,amplitude,t,sigma1,sigma4,sigma5,x3ref_inf,s_inf,mu_inf,\
         tau_inf,qd_inf,e_pos,q1,q2,q3,q4,q5"
    );
    for a in &args {
        let r: usize = a.parse().expect("a run index");
        let d = draw(1, r, n);
        let rec = run(&model, &d);
        eprintln!(
            "run {r}: masses ×{:.4}, inertias ×{:.4}, disturbance {:.3} sin(3t + {:.3}), \
             offset {:?}: {}",
            d.mass,
            d.inertia,
            d.amplitude,
            d.phase,
            d.offset,
            rec.stopped.as_deref().unwrap_or("completed")
        );
        for k in 0..rec.len() {
            let s = singular_values(&model, &mut data, &rec.q[k]);
            let x3: Vec<f64> = rec.qd[k]
                .iter()
                .zip(&rec.s[k])
                .map(|(v, s)| v - s)
                .collect();
            let q = &rec.q[k];
            println!(
                "{r},{:.4},{:.4},{:.4},{},{:.5e},{:.5e},{:.5e},{:.5e},{:.5e},{:.5e},{:.5e},{:.5e},\
                 {:.5e},{:.5},{:.5},{:.5},{:.5},{:.5}",
                d.mass,
                d.inertia,
                d.amplitude,
                rec.t[k],
                s[0],
                s[3],
                s[4],
                inf_norm(&x3),
                inf_norm(&rec.s[k]),
                inf_norm(&rec.mu[k]),
                inf_norm(&rec.tau[k]),
                inf_norm(&rec.qd[k]),
                rec.e_pos[k],
                q[0],
                q[1],
                q[2],
                q[3],
                q[4]
            );
        }
    }
}
