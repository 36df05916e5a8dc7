//! Whole robots as kinematic trees: every algorithm on a branched model, checked by routes
//! that share nothing with it but the placements: finite differences of the frame
//! placements and of the centre of mass, the kinetic energy of the bodies' finite-difference
//! motion, the gradient of the potential energy, and the identities that tie the dynamics
//! algorithms together (RNEA = M q̈ + h, ABA = RNEA⁻¹, `Ṁ − 2C` skew, `τ` with external
//! wrenches = `τ − Σ Jᵢᵀ fᵢ`). The comparison with Pinocchio on whole robots is in the Python
//! suite (`python/tests/test_tree.py`).

use cga_robotics::center_of_mass::{center_of_mass, com_jacobian, potential_energy};
use cga_robotics::chain::{Chain, FrameKind};
use cga_robotics::coriolis::coriolis_matrix;
use cga_robotics::crba::crba;
use cga_robotics::forward_kinematics::{forward_velocities, placements};
use cga_robotics::frames::{
    forward_accelerations, frame_classical_acceleration, frame_jacobian,
    frame_jacobian_time_variation, frame_placement, frame_velocity, ReferenceFrame,
};
use cga_robotics::gravity::generalized_gravity;
use cga_robotics::model::Model;
use cga_robotics::rnea::{rnea, rnea_with_external};
use cga_robotics::urdf::UrdfOptions;
use cga_robotics::{aba, aba::aba_with_external};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3, Vector6};

const REFERENCES: [ReferenceFrame; 3] = [
    ReferenceFrame::World,
    ReferenceFrame::Local,
    ReferenceFrame::LocalWorldAligned,
];

fn data_path(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

/// The branched test arm (a gripper and a head off the paper arm) and PR2 (two arms, a head,
/// a torso lift, mimic grippers), whole.
fn robots() -> Vec<(&'static str, Model)> {
    let g = Vector3::new(0.0, 0.0, -9.81);
    let load = |rel: &str| {
        let chain =
            Chain::from_urdf_tree_file(data_path(rel), None, &UrdfOptions::default()).unwrap();
        Model::from_chain(&chain, g).unwrap()
    };
    vec![
        ("branched_arm", load("tests/data/branched_arm.urdf")),
        ("pr2", load("tests/data/robots/pr2.urdf")),
    ]
}

struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    fn vector(&mut self, n: usize, r: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(-r, r)).collect()
    }
}

fn rel_err(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1e-12)
}

fn axpy(q: &[f64], h: f64, d: &[f64]) -> Vec<f64> {
    q.iter().zip(d).map(|(a, b)| a + h * b).collect()
}

#[test]
fn the_tree_is_in_topological_order_and_every_link_is_a_frame() {
    for (name, model) in robots() {
        assert!(!model.is_serial(), "{name} is a tree");
        for (i, p) in model.parents().iter().enumerate() {
            assert!(p.is_none_or(|p| p < i), "{name}: parent of {i}");
        }
        let links = model
            .frames()
            .iter()
            .filter(|f| f.kind == FrameKind::Link)
            .count();
        assert!(links > model.njoints(), "{name}: {links} link frames");
    }
    let (_, pr2) = &robots()[1];
    // PR2: two arms of 7 joints each hang from the torso lift (a branch, not a chain)
    let l = pr2.frame_id("l_gripper_palm_link").unwrap();
    let r = pr2.frame_id("r_gripper_palm_link").unwrap();
    let (bl, br) = (pr2.frames()[l].body.unwrap(), pr2.frames()[r].body.unwrap());
    let sl: Vec<usize> = pr2.supports(bl).collect();
    let sr: Vec<usize> = pr2.supports(br).collect();
    let shared: Vec<&usize> = sl.iter().filter(|j| sr.contains(j)).collect();
    assert!(sl.len() >= 7 && sr.len() >= 7, "{sl:?} {sr:?}");
    assert_eq!(
        shared.len(),
        1,
        "only the torso lift moves both hands: {shared:?}"
    );
}

#[test]
fn frame_jacobians_are_the_derivatives_of_the_frame_placements() {
    for (name, model) in robots() {
        if model.nq() != model.njoints() {
            continue; // frames are in the joint space; PR2's mimic joints are tested below
        }
        let mut data = model.data();
        let mut rng = Rng(7);
        let q = rng.vector(model.nq(), 1.0);
        let n = model.nq();
        for f in (0..model.frames().len()).step_by(3) {
            placements(&model, &mut data, &q);
            let x0 = frame_placement(&model, &data, f).to_isometry();
            let mut j = DMatrix::zeros(6, n);
            frame_jacobian(
                &model,
                &mut data,
                f,
                ReferenceFrame::LocalWorldAligned,
                &mut j,
            );
            let mut fd = DMatrix::zeros(6, n);
            let h = 1e-6;
            for k in 0..n {
                let mut e = vec![0.0; n];
                e[k] = 1.0;
                placements(&model, &mut data, &axpy(&q, h, &e));
                let xp = frame_placement(&model, &data, f).to_isometry();
                placements(&model, &mut data, &axpy(&q, -h, &e));
                let xm = frame_placement(&model, &data, f).to_isometry();
                let v = (xp.translation.vector - xm.translation.vector) / (2.0 * h);
                let dr = xp.rotation * xm.rotation.inverse();
                let w = dr.scaled_axis() / (2.0 * h);
                fd.column_mut(k)
                    .copy_from(&Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z));
            }
            let err = (&j - &fd).amax();
            assert!(err < 1e-7, "{name} frame {f}: {err:e}");
            // the other references are the same motion re-expressed
            placements(&model, &mut data, &q);
            let (r, p) = (
                x0.rotation.to_rotation_matrix().into_inner(),
                x0.translation.vector,
            );
            let mut jw = DMatrix::zeros(6, n);
            let mut jl = DMatrix::zeros(6, n);
            frame_jacobian(&model, &mut data, f, ReferenceFrame::World, &mut jw);
            frame_jacobian(&model, &mut data, f, ReferenceFrame::Local, &mut jl);
            for k in 0..n {
                let w = Vector3::new(j[(3, k)], j[(4, k)], j[(5, k)]);
                let vp = Vector3::new(j[(0, k)], j[(1, k)], j[(2, k)]);
                let vo = vp - w.cross(&p);
                assert!((Vector3::new(jw[(0, k)], jw[(1, k)], jw[(2, k)]) - vo).amax() < 1e-12);
                let lv = r.transpose() * vp;
                assert!((Vector3::new(jl[(0, k)], jl[(1, k)], jl[(2, k)]) - lv).amax() < 1e-12);
            }
        }
    }
}

#[test]
fn frame_velocity_acceleration_and_jacobian_rate_agree_with_finite_differences() {
    for (name, model) in robots() {
        if model.nq() != model.njoints() {
            continue;
        }
        let n = model.nq();
        let mut data = model.data();
        let mut rng = Rng(11);
        let (q, qd, qdd) = (rng.vector(n, 1.0), rng.vector(n, 1.0), rng.vector(n, 1.0));
        let h = 1e-6;
        for f in (1..model.frames().len()).step_by(5) {
            for reference in REFERENCES {
                let jac = |q: &[f64], data: &mut cga_robotics::model::Data| {
                    placements(&model, data, q);
                    let mut j = DMatrix::zeros(6, n);
                    frame_jacobian(&model, data, f, reference, &mut j);
                    j
                };
                let j0 = jac(&q, &mut data);
                let v = frame_velocity_at(&model, &mut data, &q, &qd, f, reference);
                let qdv = DVector::from_column_slice(&qd);
                assert!((&j0 * &qdv - v).amax() < 1e-12, "{name} {f} {reference:?}");
                // J̇ = d/dt J along q̇
                let jdot_fd = (jac(&axpy(&q, h, &qd), &mut data)
                    - jac(&axpy(&q, -h, &qd), &mut data))
                    / (2.0 * h);
                placements(&model, &mut data, &q);
                forward_velocities(&model, &mut data, &qd);
                let mut jdot = DMatrix::zeros(6, n);
                frame_jacobian_time_variation(&model, &mut data, f, reference, &mut jdot);
                let err = (&jdot - &jdot_fd).amax();
                assert!(err < 1e-6, "{name} frame {f} {reference:?}: J̇ {err:e}");
                // J q̈ + J̇ q̇ is the time derivative of the frame velocity: the spatial
                // acceleration (world, local), already the classical one at the moving
                // origin (local world aligned); the classical one adds ω × v to the first
                placements(&model, &mut data, &q);
                forward_accelerations(&model, &mut data, &qd, &qdd);
                let a = frame_classical_acceleration(&model, &data, f, reference);
                let spatial = &j0 * DVector::from_column_slice(&qdd) + &jdot * &qdv;
                let w = Vector3::new(v[3], v[4], v[5]);
                let extra = if reference == ReferenceFrame::LocalWorldAligned {
                    Vector3::zeros()
                } else {
                    w.cross(&Vector3::new(v[0], v[1], v[2]))
                };
                let expected = Vector6::new(
                    spatial[0] + extra.x,
                    spatial[1] + extra.y,
                    spatial[2] + extra.z,
                    spatial[3],
                    spatial[4],
                    spatial[5],
                );
                assert!((a - expected).amax() < 1e-9, "{name} {f} {reference:?} a");
            }
        }
    }
}

fn frame_velocity_at(
    model: &Model,
    data: &mut cga_robotics::model::Data,
    q: &[f64],
    qd: &[f64],
    f: usize,
    reference: ReferenceFrame,
) -> Vector6<f64> {
    placements(model, data, q);
    forward_velocities(model, data, qd);
    frame_velocity(model, data, f, reference)
}

/// ½ Σ (m |ċ|² + ωᵀ R I Rᵀ ω) from finite differences of each body's placement.
fn kinetic_energy_of_motion(model: &Model, q: &[f64], qd: &[f64]) -> f64 {
    let mut data = model.data();
    let h = 1e-6;
    let mut pose = |q: &[f64]| {
        placements(model, &mut data, q);
        data.placements()
            .iter()
            .map(|p| p.to_isometry())
            .collect::<Vec<_>>()
    };
    let (xp, xm, x0) = (pose(&axpy(q, h, qd)), pose(&axpy(q, -h, qd)), pose(q));
    let mut t = 0.0;
    for i in 0..model.njoints() {
        let c = model.coms()[i];
        let c = nalgebra::Point3::new(c.e1, c.e2, c.e3);
        let v = (xp[i] * c - xm[i] * c) / (2.0 * h);
        let w = (xp[i].rotation * xm[i].rotation.inverse()).scaled_axis() / (2.0 * h);
        let r: Matrix3<f64> = Rotation3::from(x0[i].rotation).into_inner();
        let iw = r * model.inertias()[i] * r.transpose();
        t += 0.5 * (model.masses()[i] * v.norm_squared() + w.dot(&(iw * w)));
    }
    t
}

#[test]
fn crba_is_the_kinetic_energy_of_the_bodies_motion() {
    for (name, model) in robots() {
        let n = model.nq();
        let mut data = model.data();
        let mut rng = Rng(3);
        for _ in 0..3 {
            let q = rng.vector(n, 1.0);
            let qd = rng.vector(n, 1.0);
            let m = crba(&model, &mut data, &q).clone();
            assert!((&m - m.transpose()).amax() < 1e-14);
            assert!(
                m.clone().cholesky().is_some(),
                "{name}: M positive definite"
            );
            let v = DVector::from_column_slice(&qd);
            let t = 0.5 * v.dot(&(&m * &v));
            let t_fd = kinetic_energy_of_motion(&model, &q, &qd);
            assert!((t - t_fd).abs() < 1e-6 * t.abs(), "{name}: {t} vs {t_fd}");
        }
    }
}

#[test]
fn the_dynamics_algorithms_agree_on_the_tree() {
    for (name, model) in robots() {
        let n = model.nq();
        let mut data = model.data();
        let mut rng = Rng(5);
        let (q, qd, qdd) = (rng.vector(n, 1.0), rng.vector(n, 1.0), rng.vector(n, 1.0));
        let m = crba(&model, &mut data, &q).clone();
        let tau = rnea(&model, &mut data, &q, &qd, &qdd).clone();
        let h = rnea(&model, &mut data, &q, &qd, &vec![0.0; n]).clone();
        let mqdd = &m * DVector::from_column_slice(&qdd);
        assert!(
            (&tau - (&mqdd + &h)).amax() < 1e-10 * tau.amax(),
            "{name}: RNEA = M q̈ + h"
        );
        let back = aba::aba(&model, &mut data, &q, &qd, tau.as_slice()).unwrap();
        let err = (back - DVector::from_column_slice(&qdd)).amax();
        assert!(err < 1e-8, "{name}: ABA(RNEA) {err:e}");
        // g = RNEA(q, 0, 0) = ∂V/∂q
        let g = generalized_gravity(&model, &mut data, &q).clone();
        let g2 = rnea(&model, &mut data, &q, &vec![0.0; n], &vec![0.0; n]).clone();
        assert!((&g - &g2).amax() < 1e-12 * g.amax().max(1.0), "{name}: g");
        let eps = 1e-6;
        for k in 0..n {
            let mut e = vec![0.0; n];
            e[k] = 1.0;
            let dv = (potential_energy(&model, &mut data, &axpy(&q, eps, &e))
                - potential_energy(&model, &mut data, &axpy(&q, -eps, &e)))
                / (2.0 * eps);
            assert!(
                (dv - g[k]).abs() < 1e-6 * g.amax().max(1.0),
                "{name}: ∂V/∂q{k}"
            );
        }
        // C q̇ = h − g and Ṁ − 2C skew
        let c = coriolis_matrix(&model, &mut data, &q, &qd).clone();
        let cqd = &c * DVector::from_column_slice(&qd);
        assert!(
            (&cqd - (&h - &g)).amax() < 1e-9 * h.amax().max(1.0),
            "{name}: C q̇"
        );
        let mdot = (crba(&model, &mut data, &axpy(&q, eps, &qd)).clone()
            - crba(&model, &mut data, &axpy(&q, -eps, &qd)).clone())
            / (2.0 * eps);
        let s = &mdot - &c * 2.0;
        assert!(
            (&s + s.transpose()).amax() < 1e-6 * mdot.amax().max(1.0),
            "{name}: skew"
        );
    }
}

#[test]
fn external_wrenches_act_through_the_local_jacobians() {
    for (name, model) in robots() {
        if model.nq() != model.njoints() {
            continue;
        }
        let n = model.nq();
        let mut data = model.data();
        let mut rng = Rng(9);
        let (q, qd, qdd) = (rng.vector(n, 1.0), rng.vector(n, 1.0), rng.vector(n, 1.0));
        let f_ext: Vec<Vector6<f64>> = (0..n)
            .map(|_| Vector6::from_iterator(rng.vector(6, 5.0)))
            .collect();
        let tau = rnea(&model, &mut data, &q, &qd, &qdd).clone();
        let tau_f = rnea_with_external(&model, &mut data, &q, &qd, &qdd, &f_ext).clone();
        // τ − Σ J_iᵀ f_i, J_i the LOCAL Jacobian of the frame of body i's joint
        let mut expected = tau.clone();
        placements(&model, &mut data, &q);
        for (i, f) in f_ext.iter().enumerate() {
            let frame = model.frame_id(&model.joint_names()[i]).unwrap();
            let mut j = DMatrix::zeros(6, n);
            frame_jacobian(&model, &mut data, frame, ReferenceFrame::Local, &mut j);
            expected -= j.transpose() * f;
        }
        let err = (&tau_f - &expected).amax() / expected.amax();
        assert!(err < 1e-12, "{name}: {err:e}");
        let qdd_back = aba_with_external(&model, &mut data, &q, &qd, tau_f.as_slice(), &f_ext)
            .unwrap()
            .clone();
        let err = (qdd_back - DVector::from_column_slice(&qdd)).amax();
        assert!(err < 1e-8, "{name}: ABA with f_ext {err:e}");
    }
}

#[test]
fn the_centre_of_mass_jacobian_is_its_derivative() {
    for (name, model) in robots() {
        if model.nq() != model.njoints() {
            continue;
        }
        let n = model.nq();
        let mut data = model.data();
        let q = Rng(13).vector(n, 1.0);
        placements(&model, &mut data, &q);
        let mut j = DMatrix::zeros(3, n);
        com_jacobian(&model, &mut data, &mut j);
        let h = 1e-6;
        for k in 0..n {
            let mut e = vec![0.0; n];
            e[k] = 1.0;
            placements(&model, &mut data, &axpy(&q, h, &e));
            let cp = center_of_mass(&model, &mut data);
            placements(&model, &mut data, &axpy(&q, -h, &e));
            let cm = center_of_mass(&model, &mut data);
            let fd = (cp - cm) / (2.0 * h);
            assert!((fd - j.column(k)).amax() < 1e-8, "{name}: column {k}");
        }
    }
}

#[test]
fn a_serial_chain_is_the_tree_whose_parents_are_the_previous_joints() {
    let chain = Chain::paper_arm();
    let mut tree = chain.clone();
    tree.parents = (0..5).map(|i: usize| i.checked_sub(1)).collect();
    let g = Vector3::new(0.0, -9.81, 0.0);
    let (a, b) = (
        Model::from_chain(&chain, g).unwrap(),
        Model::from_chain(&tree, g).unwrap(),
    );
    assert!(a.is_serial() && b.is_serial());
    let mut bad = chain.clone();
    bad.parents = vec![None, Some(0), Some(2), Some(2), Some(3)];
    assert!(
        bad.validate().is_err(),
        "a parent after its child is refused"
    );
    let q = [0.1, 1.2, 0.3, 1.4, 0.5];
    let (mut da, mut db) = (a.data(), b.data());
    assert_eq!(
        rel_err(crba(&a, &mut da, &q), &crba(&b, &mut db, &q).clone()),
        0.0
    );
}

/// A URDF of `n` links: a binary tree of revolute joints, each link with an inertial.
fn big_urdf(n: usize) -> String {
    let mut s = String::with_capacity(n * 100);
    s.push_str("<robot name=\"big\">\n<link name=\"l0\"/>\n");
    for i in 1..n {
        s.push_str(&format!(
            "<link name=\"l{i}\"><inertial><mass value=\"0.1\"/><inertia ixx=\"1e-3\" ixy=\"0\" ixz=\"0\" iyy=\"1e-3\" iyz=\"0\" izz=\"1e-3\"/></inertial></link>\n\
             <joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/><origin xyz=\"0 0 0.01\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            (i - 1) / 2
        ));
    }
    s.push_str("</robot>\n");
    s
}

#[test]
fn a_large_tree_imports_in_linear_time() {
    // the link count doubles: a linear import takes about twice the time (a quadratic one
    // four times); the larger is 110 000 links, about 40 MB of XML
    let time = |n: usize| {
        let xml = big_urdf(n);
        let t = std::time::Instant::now();
        let chain = Chain::from_urdf_tree_str(&xml, None, &UrdfOptions::default()).unwrap();
        let dt = t.elapsed().as_secs_f64();
        assert_eq!(chain.joints.len(), n - 1);
        assert!(chain.parent(n - 2).is_some());
        dt
    };
    let small = time(55_000);
    let large = time(110_000);
    eprintln!("55 000 links: {small:.3} s, 110 000 links: {large:.3} s");
    assert!(
        large < 3.5 * small + 0.05,
        "{small} s then {large} s: not linear"
    );
}
