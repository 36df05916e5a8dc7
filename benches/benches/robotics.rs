//! Kinematics and dynamics of cga-robotics for the paper's 5-DoF arm (`Model::paper_arm()`)
//! and a Franka-Panda-like 7-DoF arm read from `benches/data/panda.urdf` (tool at the flange,
//! `panda_link8`; gravity −9.81 m/s² along z).
//!
//! Groups `robotics_paper5/*` and `robotics_panda7/*`; the variants:
//!
//! - `fk`: forward kinematics (joint motors, partial products, axes, centres of mass, tool
//!   point, line and frame);
//! - `jacobians_from_fk`: the paper's point and line Jacobians (CGA columns), the geometric
//!   and z-axis Jacobians, from the kinematics already computed;
//! - `jacobian`: forward kinematics then all those Jacobians (what Pinocchio's
//!   `computeJointJacobians` measures);
//! - `crba`: the joint-space mass matrix `M(q)` (kinematics included);
//! - `coriolis_matrix`: `C(q, q̇)` (kinematics included); `coriolis_qd`: `C(q, q̇) q̇`;
//! - `gravity`: `g(q)` (kinematics included);
//! - `rnea`: inverse dynamics `τ = M q̈ + C q̇ + g` (kinematics included);
//! - `forward_dynamics`: `q̈ = M⁻¹(τ − C q̇ − g)` by CRBA, Newton–Euler and Cholesky
//!   (kinematics included; the counterpart of Pinocchio's ABA row);
//! - `controller_super_twisting`, `controller_computed_torque`: one control period of the
//!   block super-twisting pose controller (`τ = M(δJ + u1) + C q̇ + g`) and of the
//!   computed-torque task-space PD (the paper's reference for the paper arm; the same path
//!   moved in front of the Panda).
//!
//! The inputs are random but fixed and within the joint limits; the `Data` workspace is
//! allocated once, as the library intends (none of the algorithms allocates).

use cga_robotics::control::{
    ComputedTorquePd, Controller, PdGains, Reference, SuperTwistingController, SuperTwistingGains,
};
use cga_robotics::model::{Data, Model};
use cga_robotics::{coriolis, crba, forward_dynamics, forward_kinematics, gravity, jacobian, rnea};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use std::time::Duration;

/// SplitMix64, uniform in `[0, 1)`.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn panda() -> Model {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/panda.urdf");
    let model = Model::from_urdf_file(path, "panda_link8", Vector3::new(0.0, 0.0, -9.81))
        .expect("benches/data/panda.urdf is a valid 7-DoF chain");
    // The flange at q = 0 is at (a7, 0, d1 + d3 + d5 − d_flange) = (0.088, 0, 0.926) m, and
    // in Franka's "ready" pose at (0.3069, 0, 0.5903) m (the hand's TCP, 0.1034 m further
    // along the flange z axis, is the often-quoted (0.3069, 0, 0.4869)).
    let mut data = Data::new(&model);
    let pi = std::f64::consts::PI;
    for (q, x) in [
        ([0.0; 7], [0.088, 0.0, 0.926]),
        (
            [
                0.0,
                -pi / 4.0,
                0.0,
                -3.0 * pi / 4.0,
                0.0,
                pi / 2.0,
                pi / 4.0,
            ],
            [0.3069, 0.0, 0.5903],
        ),
    ] {
        forward_kinematics::forward_kinematics(&model, &mut data, &q);
        let err = (data.tool_position() - Vector3::from(x)).norm();
        assert!(
            err < 1e-3,
            "panda flange at {:?}, expected {x:?}",
            data.tool_position()
        );
    }
    model
}

fn bench_arm(c: &mut Criterion, label: &str, model: &Model, reference: &Reference, seed: u64) {
    let n = model.nq();
    let mut rng = Rng(seed);
    let q: Vec<f64> = model
        .position_limits()
        .iter()
        .map(|&(lo, hi)| {
            let (lo, hi) = (lo.max(-3.0), hi.min(3.0));
            lo + (hi - lo) * rng.unit()
        })
        .collect();
    let qd: Vec<f64> = (0..n).map(|_| 2.0 * rng.unit() - 1.0).collect();
    let qdd: Vec<f64> = (0..n).map(|_| 2.0 * rng.unit() - 1.0).collect();
    let mut data = Data::new(model);
    let tau: Vec<f64> = rnea::rnea(model, &mut data, &q, &qd, &qdd)
        .iter()
        .copied()
        .collect();

    // Forward dynamics of the inverse dynamics' torques gives back q̈.
    let back = forward_dynamics::forward_dynamics(model, &mut data, &q, &qd, &tau)
        .expect("a positive definite mass matrix");
    let err = back
        .iter()
        .zip(&qdd)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        err < 1e-8,
        "{label}: forward ∘ inverse dynamics off by {err:e}"
    );

    let mut g = c.benchmark_group(format!("robotics_{label}"));
    g.bench_function("fk", |b| {
        b.iter(|| forward_kinematics::forward_kinematics(model, &mut data, black_box(&q)))
    });
    forward_kinematics::forward_kinematics(model, &mut data, &q);
    g.bench_function("jacobians_from_fk", |b| {
        b.iter(|| {
            jacobian::jacobians_from_kinematics(model, black_box(&mut data));
        })
    });
    g.bench_function("jacobian", |b| {
        b.iter(|| {
            jacobian::compute_jacobians(model, &mut data, black_box(&q));
        })
    });
    g.bench_function("crba", |b| {
        b.iter(|| {
            crba::crba(model, &mut data, black_box(&q));
        })
    });
    g.bench_function("coriolis_matrix", |b| {
        b.iter(|| {
            coriolis::coriolis_matrix(model, &mut data, black_box(&q), black_box(&qd));
        })
    });
    g.bench_function("coriolis_qd", |b| {
        b.iter(|| {
            coriolis::coriolis_times_qd(model, &mut data, black_box(&q), black_box(&qd));
        })
    });
    g.bench_function("gravity", |b| {
        b.iter(|| {
            gravity::generalized_gravity(model, &mut data, black_box(&q));
        })
    });
    g.bench_function("rnea", |b| {
        b.iter(|| {
            rnea::rnea(
                model,
                &mut data,
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
            );
        })
    });
    g.bench_function("forward_dynamics", |b| {
        b.iter(|| {
            let _ = forward_dynamics::forward_dynamics(
                model,
                &mut data,
                black_box(&q),
                black_box(&qd),
                black_box(&tau),
            );
        })
    });
    let mut st =
        SuperTwistingController::new(model, SuperTwistingGains::default(), reference.clone());
    let mut t = 0.0;
    g.bench_function("controller_super_twisting", |b| {
        b.iter(|| {
            t += 1e-3;
            st.step(black_box(t), black_box(&q), black_box(&qd), 1e-3)
                .len()
        })
    });
    let mut ct = ComputedTorquePd::new(model, PdGains::default(), reference.clone());
    let mut t = 0.0;
    g.bench_function("controller_computed_torque", |b| {
        b.iter(|| {
            t += 1e-3;
            ct.step(black_box(t), black_box(&q), black_box(&qd), 1e-3)
                .len()
        })
    });
    g.finish();
}

fn robotics(c: &mut Criterion) {
    bench_arm(
        c,
        "paper5",
        &Model::paper_arm(),
        &Reference::paper(),
        0x7061,
    );
    // The paper's path (cm), moved in front of the Panda: centre (45, 0, 50) cm, tool line
    // pointing down.
    let panda_reference = Reference {
        center: [45.0, 0.0, 50.0],
        direction: [0.0, 0.0, -1.0],
        ..Reference::paper()
    };
    bench_arm(c, "panda7", &panda(), &panda_reference, 0x7037);
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(30);
    targets = robotics
}
criterion_main!(benches);
