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
//! - `placements`: the joint motors and their partial products only;
//! - `fk_full`: forward kinematics and every axis and centre of mass (the work the single
//!   forward-kinematics pass used to do);
//! - `forward_dynamics`: `q̈ = M⁻¹(τ − C q̇ − g)` by the articulated-body algorithm
//!   (kinematics included; the counterpart of Pinocchio's ABA row);
//!   `forward_dynamics_crba`: the same by CRBA, Newton–Euler and Cholesky;
//! - `controller_super_twisting`, `controller_computed_torque`: one control period of the
//!   block super-twisting pose controller (`τ = M(δJ + u1) + C q̇ + g`) and of the
//!   computed-torque task-space PD (the paper's reference for the paper arm; the same path
//!   moved in front of the Panda).
//!
//! - `simulate_default_10s` (paper arm only): the default scenario's 10 s run (super-twisting,
//!   RK4 at 1 kHz), in memory, no output written.
//!
//! The inputs are random but fixed and within the joint limits; the `Data` workspace is
//! allocated once, as the library intends (none of the algorithms allocates).
//!
//! Before the criterion groups, a paired A/B section (same process, same 64 states, the two
//! variants alternating over 15 rounds) prints the ratio new ÷ old with its spread for the
//! variants that exist side by side: the split forward kinematics against the former single
//! pass (a copy of it, below), ABA against CRBA + Cholesky.

use cga_robotics::cga::{Line, Motor, Point};
use cga_robotics::chain::JointKind;
use cga_robotics::control::{
    ComputedTorquePd, Controller, PdGains, Reference, SuperTwistingController, SuperTwistingGains,
};
use cga_robotics::model::{Data, Model};
use cga_robotics::{coriolis, crba, forward_dynamics, forward_kinematics, gravity, jacobian, rnea};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use std::time::{Duration, Instant};

/// The former `forward_kinematics` (before the passes were split), kept for the paired A/B
/// comparison: every joint motor, placement, axis (generated sandwich), centre of mass and
/// the tool in one pass.
struct OldFk {
    motors: Vec<Motor>,
    placements: Vec<Motor>,
    axes: Vec<Line>,
    coms: Vec<Point>,
    tool: (Motor, Point, Line),
}

impl OldFk {
    fn new(n: usize) -> Self {
        OldFk {
            motors: vec![Motor::one(); n],
            placements: vec![Motor::one(); n],
            axes: vec![Line::zero(); n],
            coms: vec![Point::zero(); n],
            tool: (Motor::one(), Point::zero(), Line::zero()),
        }
    }

    fn run(&mut self, model: &Model, q: &[f64]) -> f64 {
        let axes = model.axes();
        let kinds: &[JointKind] = model.joint_kinds();
        let coms = model.coms();
        let mut p = Motor::one();
        for j in 0..model.nq() {
            let s = axes[j];
            let m = forward_kinematics::joint_motor(kinds[j], s, q[j]);
            self.motors[j] = m;
            if j == 0 {
                self.axes[0] = s;
                p = m;
            } else {
                self.axes[j] = p >> s;
                p = p * m;
            }
            self.placements[j] = p;
            self.coms[j] = p >> coms[j];
        }
        self.tool = (
            p * model.tool_frame(),
            p >> model.tool_point(),
            p >> model.tool_line(),
        );
        self.tool.1.e1
    }
}

/// Alternates `a` and `b` over `rounds` rounds of `calls` calls each; the median, min and
/// max over rounds of the per-round ratio time(a) / time(b).
fn paired(rounds: usize, mut a: impl FnMut() -> f64, mut b: impl FnMut() -> f64) -> Paired {
    let mut sink = 0.0;
    // calibrate: about 20 ms per variant and round
    let t0 = Instant::now();
    let mut calls = 0usize;
    while t0.elapsed() < Duration::from_millis(20) {
        sink += a();
        calls += 1;
    }
    let mut ratios = Vec::with_capacity(rounds);
    let mut a_ns = Vec::with_capacity(rounds);
    for r in 0..rounds {
        let time = |f: &mut dyn FnMut() -> f64, sink: &mut f64| {
            let t = Instant::now();
            for _ in 0..calls {
                *sink += f();
            }
            t.elapsed().as_secs_f64()
        };
        let (ta, tb) = if r % 2 == 0 {
            let ta = time(&mut a, &mut sink);
            (ta, time(&mut b, &mut sink))
        } else {
            let tb = time(&mut b, &mut sink);
            (time(&mut a, &mut sink), tb)
        };
        ratios.push(ta / tb);
        a_ns.push(ta / calls as f64 * 1e9);
    }
    black_box(sink);
    ratios.sort_by(f64::total_cmp);
    a_ns.sort_by(f64::total_cmp);
    (
        ratios[rounds / 2],
        ratios[0],
        ratios[rounds - 1],
        a_ns[rounds / 2],
    )
}

/// Median, min and max ratio, and the first variant's median ns/call.
type Paired = (f64, f64, f64, f64);

struct States {
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
    tau: Vec<Vec<f64>>,
}

fn states(model: &Model, seed: u64, count: usize) -> States {
    let n = model.nq();
    let mut rng = Rng(seed);
    let mut s = States {
        q: Vec::new(),
        qd: Vec::new(),
        tau: Vec::new(),
    };
    for _ in 0..count {
        s.q.push(
            model
                .position_limits()
                .iter()
                .map(|&(lo, hi)| {
                    let (lo, hi) = (lo.max(-3.0), hi.min(3.0));
                    lo + (hi - lo) * rng.unit()
                })
                .collect(),
        );
        s.qd.push((0..n).map(|_| 2.0 * rng.unit() - 1.0).collect());
        s.tau.push((0..n).map(|_| 2.0 * rng.unit() - 1.0).collect());
    }
    s
}

/// The paired A/B section: prints one table row per comparison.
fn paired_section(label: &str, model: &Model, seed: u64) {
    let s = states(model, seed, 64);
    let mut d1 = Data::new(model);
    let mut d2 = Data::new(model);
    let mut old = OldFk::new(model.nq());
    // the variants agree before they are timed
    for k in 0..s.q.len() {
        forward_kinematics::forward_kinematics(model, &mut d1, &s.q[k]);
        old.run(model, &s.q[k]);
        assert!(
            (d1.tool_position() - Vector3::new(old.tool.1.e1, old.tool.1.e2, old.tool.1.e3)).norm()
                < 1e-12
        );
        forward_kinematics::update_axes_and_coms(model, &mut d1);
        for j in 0..model.nq() {
            let (a, b) = (d1.axes()[j], old.axes[j]);
            assert!(
                (a.direction() - b.direction()).norm() + (a.moment() - b.moment()).norm() < 1e-12
            );
        }
        let a = forward_dynamics::forward_dynamics(model, &mut d1, &s.q[k], &s.qd[k], &s.tau[k])
            .unwrap()
            .clone();
        let b =
            forward_dynamics::forward_dynamics_crba(model, &mut d2, &s.q[k], &s.qd[k], &s.tau[k])
                .unwrap();
        assert!((a - b).amax() < 1e-9 * b.amax().max(1.0));
    }
    let n = s.q.len();
    let mut k1 = 0;
    let mut k2 = 0;
    let rows: Vec<(&str, Paired)> = vec![
        (
            "forward_kinematics ÷ former single FK pass",
            paired(
                15,
                || {
                    k1 = (k1 + 1) % n;
                    forward_kinematics::forward_kinematics(model, &mut d1, black_box(&s.q[k1]));
                    d1.tool_position().x
                },
                || {
                    k2 = (k2 + 1) % n;
                    old.run(model, black_box(&s.q[k2]))
                },
            ),
        ),
        (
            "forward_kinematics_full ÷ former single FK pass",
            paired(
                15,
                || {
                    k1 = (k1 + 1) % n;
                    forward_kinematics::forward_kinematics_full(
                        model,
                        &mut d1,
                        black_box(&s.q[k1]),
                    );
                    d1.axes()[0].e12
                },
                || {
                    k2 = (k2 + 1) % n;
                    old.run(model, black_box(&s.q[k2]))
                },
            ),
        ),
        (
            "forward_dynamics (ABA) ÷ forward_dynamics_crba",
            paired(
                15,
                || {
                    k1 = (k1 + 1) % n;
                    forward_dynamics::forward_dynamics(
                        model,
                        &mut d1,
                        black_box(&s.q[k1]),
                        &s.qd[k1],
                        &s.tau[k1],
                    )
                    .unwrap()[0]
                },
                || {
                    k2 = (k2 + 1) % n;
                    forward_dynamics::forward_dynamics_crba(
                        model,
                        &mut d2,
                        black_box(&s.q[k2]),
                        &s.qd[k2],
                        &s.tau[k2],
                    )
                    .unwrap()[0]
                },
            ),
        ),
    ];
    for (what, (med, lo, hi, ns)) in rows {
        println!("| {label} | {what} | {med:.2} | {lo:.2}–{hi:.2} | {ns:.0} |");
    }
}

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
    g.bench_function("placements", |b| {
        b.iter(|| forward_kinematics::placements(model, &mut data, black_box(&q)))
    });
    g.bench_function("fk_full", |b| {
        b.iter(|| forward_kinematics::forward_kinematics_full(model, &mut data, black_box(&q)))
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
    g.bench_function("forward_dynamics_crba", |b| {
        b.iter(|| {
            let _ = forward_dynamics::forward_dynamics_crba(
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

/// A generated chain of `n` revolute joints (axes turning along the chain, links 0.1 m) for
/// the `eval` scaling rows.
fn long_chain(n: usize) -> Model {
    use cga_robotics::chain::{Body, Chain, Joint, ToolFrame};
    use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion};
    let mut rng = Rng(n as u64);
    let mut origin = Point3::origin();
    let (mut joints, mut bodies) = (Vec::new(), Vec::new());
    for i in 0..n {
        let dir = Unit::new_normalize(Vector3::new(rng.unit() - 0.5, rng.unit() - 0.5, 1.0));
        joints.push(Joint {
            name: format!("j{i}"),
            kind: JointKind::Revolute,
            point: origin,
            direction: dir,
            limits: None,
            frame: Isometry3::from_parts(
                Translation3::from(origin.coords),
                UnitQuaternion::identity(),
            ),
            mimic: None,
        });
        let step = Vector3::new(0.1 * (rng.unit() - 0.5), 0.1 * (rng.unit() - 0.5), 0.1);
        bodies.push(Body {
            name: format!("b{i}"),
            mass: 0.5 + rng.unit(),
            com: origin + step * 0.5,
            inertia: Matrix3::from_diagonal_element(1e-3),
        });
        origin += step;
    }
    let chain = Chain {
        name: format!("chain{n}"),
        joints,
        bodies,
        tool: ToolFrame {
            name: "tool".into(),
            pose: Isometry3::from_parts(
                Translation3::from(origin.coords),
                UnitQuaternion::identity(),
            ),
            body: None,
        },
        parents: Vec::new(),
        frames: Vec::new(),
        base: None,
    };
    Model::from_chain(&chain, Vector3::new(0.0, 0.0, -9.81)).expect("a valid generated chain")
}

fn robotics(c: &mut Criterion) {
    // the paired section only on request (it takes a minute): ROBOTICS_PAIRED=1
    if std::env::var_os("ROBOTICS_PAIRED").is_some() {
        println!(
            "| robot | comparison | median ratio | min–max over rounds | first variant, ns/call |"
        );
        println!("| --- | --- | ---: | ---: | ---: |");
        paired_section("paper arm", &Model::paper_arm(), 0x5041);
        paired_section("panda", &panda(), 0x5037);
    }
    {
        // eval (every quantity, the JSON-ready output) per state on long chains
        let mut g = c.benchmark_group("robotics_eval");
        g.sample_size(10);
        for n in [50, 200, 1000] {
            let model = long_chain(n);
            let s = states(&model, 0xe7a1, 1);
            let state = cga_robotics::eval::StateIn {
                q: s.q[0].clone(),
                qd: Some(s.qd[0].clone()),
                qdd: Some(s.tau[0].clone()),
                tau_in: Some(s.tau[0].clone()),
            };
            let mut data = Data::new(&model);
            g.bench_function(format!("eval_state_chain{n}"), |b| {
                b.iter(|| {
                    cga_robotics::eval::eval_state(&model, &mut data, 0, black_box(&state))
                        .unwrap()
                        .mass_matrix
                        .len()
                })
            });
        }
        g.finish();
    }
    let scenario = cga_robotics::scenario::Scenario::new(Default::default())
        .expect("the default scenario is valid");
    {
        let mut g = c.benchmark_group("robotics_simulate");
        g.sample_size(10);
        g.bench_function("simulate_default_10s", |b| {
            b.iter(|| scenario.run().t.len())
        });
        g.finish();
    }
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
