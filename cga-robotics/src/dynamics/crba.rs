//! The joint-space mass matrix `M(q)` (the paper's eqs. 13–16), by the composite rigid body
//! algorithm on the motor-transported axes.
//!
//! The paper writes `M = Vᵀ m V + M_I` with `V_ij = x'_cm,i · L'_j` (`j ≤ i`). The entries of
//! `V` are conformal vectors, so `Vᵀ m V` must be read with inner products of their Euclidean
//! parts (the com velocities): `Vᵀ m V = Σ_i m_i J_viᵀ J_vi` exactly. The paper's rotational
//! term `M_I = δ I` is only right when all axes are parallel; the full term is
//! `Σ_i J_ωiᵀ (R_i I_i R_iᵀ) J_ωi`, the inertia acting on the motor-transported axes. So
//!
//! `M(q) = Σ_i m_i J_viᵀ J_vi + J_ωiᵀ (R_i I_i R_iᵀ) J_ωi`,
//!
//! which [`mass_matrix_paper_form`] evaluates literally (O(n³)). [`crba`] computes the same
//! matrix in O(n²): with each body's spatial inertia about the world origin `𝕀_i` (mass,
//! first moment `m_i c'_i`, rotational inertia `R_i I_i R_iᵀ + m_i(|c'_i|² 1 − c'_i c'_iᵀ)`)
//! acting on a screw bivector through its Plücker coordinates, and the composite inertias
//! `𝕀^c_i = Σ_{k ∈ subtree(i)} 𝕀_k` (a plain sum: everything is in world axes), `M_ij = S'_j · 𝕀^c_i S'_i`
//! for `j ≤ i`, the power pairing of an axis with the momentum wrench of another.

use crate::cga::{Line, Point};
use crate::forward_kinematics::{act_point, motor_action, placements};
use crate::kinematics::bodies::{lanes_in_memory, splat, AxisLanes, L4};
use crate::model::{Data, Model, SpatialInertia};
use nalgebra::{DMatrix, Vector3};

/// The mass matrix from the placements already in `data` (after
/// [`placements`] or [`forward_kinematics`](crate::forward_kinematics::forward_kinematics)), O(n²).
pub fn crba_from_kinematics<'d>(model: &Model, data: &'d mut Data) -> &'d DMatrix<f64> {
    // mimic joints: run on the joint-space model, reduce the results (crate::mimic)
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::crba_from_kinematics(mm, data);
    }
    data.ensure_inertias(model);
    let n = model.nq();
    if model.is_serial() {
        composite_columns(
            &data.inertias[..n],
            &data.axes[..n],
            &data.axis_rows,
            &mut data.mass_matrix.as_mut_slice()[..n * n],
        );
    } else {
        tree_composite_columns(
            model.parents(),
            &data.inertias[..n],
            &data.axes[..n],
            &mut data.composites[..n],
            &mut data.mass_matrix.as_mut_slice()[..n * n],
        );
    }
    &data.mass_matrix
}

/// [`composite_columns`] on a tree: the composite inertia `𝕀^c_i` of the subtree at body `i`
/// (its children's added into it from the leaves back), and `M_ji = S'_j · 𝕀^c_i S'_i` for
/// the supports `j` of `i` only; the other entries (bodies on other branches) stay zero, as
/// [`Data::new`] left them.
fn tree_composite_columns(
    parents: &[Option<usize>],
    inertias: &[SpatialInertia],
    axes: &[Line],
    composites: &mut [SpatialInertia],
    mass: &mut [f64],
) {
    let n = axes.len();
    composites.copy_from_slice(&inertias[..n]);
    for i in (0..n).rev() {
        let comp = composites[i];
        let f = comp.apply(&axes[i]);
        let mut j = Some(i);
        while let Some(k) = j {
            let m = f.pair(&axes[k]);
            mass[i * n + k] = m;
            mass[k * n + i] = m;
            j = parents[k];
        }
        if let Some(p) = parents[i] {
            composites[p] = composites[p].add(&comp);
        }
    }
}

/// The composite inertias `𝕀^c_i` from the tool backwards, each column `M_ji = S'_j · 𝕀^c_i S'_i`
/// (`j ≤ i`) written into the column-major `mass` and mirrored into row `i`. The pairings of
/// the wrench `𝕀^c_i S'_i` with the axes are taken four axes at a time, on the axes' rows of
/// four lanes (`rows`, as the per-body pass leaves them).
#[inline]
fn composite_columns(
    inertias: &[SpatialInertia],
    axes: &[Line],
    rows: &[AxisLanes],
    mass: &mut [f64],
) {
    let n = axes.len();
    let inertias = &inertias[..n];
    let mass = &mut mass[..n * n];
    let mut comp = SpatialInertia::default();
    for i in (0..n).rev() {
        comp = comp.add(&inertias[i]);
        let f = comp.apply(&axes[i]);
        let (fm, ff) = (f.moment, f.force);
        // S · F over the line coefficients (e12, e13, e23, e1i, e2i, e3i)
        let c = [fm.z, -fm.y, fm.x, ff.x, ff.y, ff.z].map(splat);
        for (g, r) in rows[..=i / 4].iter().enumerate() {
            let acc = c[0] * L4(r[0])
                + c[1] * L4(r[1])
                + c[2] * L4(r[2])
                + c[3] * L4(r[3])
                + c[4] * L4(r[4])
                + c[5] * L4(r[5]);
            let [v] = lanes_in_memory([acc]);
            for (l, &m) in v.iter().enumerate().take((i + 1 - 4 * g).min(4)) {
                let j = 4 * g + l;
                mass[i * n + j] = m;
                mass[j * n + i] = m;
            }
        }
    }
}

/// The placements then [`crba_from_kinematics`]: the mass matrix `M(q)`.
///
/// # Panics
///
/// If `q.len() != model.nq()`.
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DMatrix<f64> {
    placements(model, data, q);
    crba_from_kinematics(model, data)
}

/// The mass matrix as the corrected paper formula reads it,
/// `Σ_i m_i J_viᵀ J_vi + J_ωiᵀ (R_i I_i R_iᵀ) J_ωi` with `J_vi` column `j ≤ i` the Euclidean
/// part of `x'_cm,i · S'_j` and `J_ωi` column `j` the direction of `S'_j`, from the kinematics
/// placements and axes in `data` (the axes are current after [`crba`],
/// [`update_axes_and_coms`](crate::forward_kinematics::update_axes_and_coms) or the Jacobians;
/// the centres of mass are moved here), written into `out` (n×n). O(n³); a cross-check of
/// [`crba`].
///
/// # Panics
///
/// If `out` is not n×n.
pub fn mass_matrix_paper_form(model: &Model, data: &Data, out: &mut DMatrix<f64>) {
    // mimic joints: run on the joint-space model, reduce the results (crate::mimic)
    if let Some(mm) = model.mimic_model() {
        return crate::mimic::mass_matrix_paper_form(mm, data, out);
    }
    let n = model.nq();
    assert_eq!(out.shape(), (n, n), "out must be {n}×{n}");
    out.fill(0.0);
    for i in 0..n {
        let x = act_point(&motor_action(&data.placements[i]), &model.coms()[i]);
        let m = model.masses()[i];
        let r = data.placements[i].rotation_matrix();
        let iw = r * model.inertias()[i] * r.transpose();
        for j in model.supports(i) {
            let vj = Point::from(x | data.axes[j]).euclidean_part();
            let wj = data.axes[j].direction();
            for k in model.supports(i) {
                let vk: Vector3<f64> = Point::from(x | data.axes[k]).euclidean_part();
                let wk = data.axes[k].direction();
                out[(j, k)] += m * vj.dot(&vk) + wj.dot(&(iw * wk));
            }
        }
    }
}
