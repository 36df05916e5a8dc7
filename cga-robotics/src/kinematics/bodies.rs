//! The per-body pass after the placements, four bodies at a time.
//!
//! Each body's axis, centre of mass and spatial inertia depend on its own placement only. The
//! placements pass also writes the placements' coefficients four bodies side by side
//! ([`MotorLanes`]), the model keeps its per-body constants the same way ([`BodyLanes`]), and
//! the pass below computes four bodies per step on [`L4`] values, which the compiler keeps in
//! SIMD registers; the results are written back per body. A last group of fewer than four
//! bodies is padded with the identity placement and a massless body. The formulas are those
//! of the scalar helpers: the placement's action `x ↦ R x + t` (the rotation matrix of
//! [`Motor::rotation_matrix`](crate::cga::Motor::rotation_matrix), the translation of
//! `motor_translation`), the line `(R n, R m + t × R n)`, the point
//! `(R x + t, ei + t · R x + ½ |t|²)`, the inertia `R I_c Rᵀ` (`Sym3::rotated`) moved to
//! the origin (`SpatialInertia::from_com`).

// (The lane transposes index rows and lanes by number.)
#![allow(clippy::needless_range_loop)]

use crate::cga::{Line, Motor, Point};
use crate::model::{SpatialInertia, Sym3};
use nalgebra::Vector3;
use std::ops::{Add, Mul, Neg, Sub};

/// Four lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct L4(pub(crate) [f64; 4]);

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for L4 {
            type Output = L4;
            #[inline(always)]
            fn $f(self, o: L4) -> L4 {
                L4([
                    self.0[0] $op o.0[0],
                    self.0[1] $op o.0[1],
                    self.0[2] $op o.0[2],
                    self.0[3] $op o.0[3],
                ])
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);

impl Neg for L4 {
    type Output = L4;
    #[inline(always)]
    fn neg(self) -> L4 {
        L4([-self.0[0], -self.0[1], -self.0[2], -self.0[3]])
    }
}

#[inline(always)]
pub(crate) fn splat(x: f64) -> L4 {
    L4([x; 4])
}

/// The coefficients `(scalar, e12, e13, e23, e1i, e2i, e3i, e123i)` of four placements, one
/// row of four lanes per coefficient.
pub(crate) type MotorLanes = [[f64; 4]; 8];

/// The coefficients `(e12, e13, e23, e1i, e2i, e3i)` of four lines, one row of four lanes
/// per coefficient.
pub(crate) type AxisLanes = [[f64; 4]; 6];

/// The identity placements of a group.
pub(crate) const IDENTITY_LANES: MotorLanes = {
    let mut m = [[0.0; 4]; 8];
    m[0] = [1.0; 4];
    m
};

/// Writes placement `j` into its group's lanes.
#[inline(always)]
pub(crate) fn set_motor(lanes: &mut [MotorLanes], j: usize, m: &Motor) {
    let (g, l) = (&mut lanes[j / 4], j % 4);
    let a = m.to_array();
    for k in 0..8 {
        g[k][l] = a[k];
    }
}

/// The constants of four bodies, one row of four lanes per coefficient: the axes at `q = 0`
/// `(e12, e13, e23, e1i, e2i, e3i)`, the centres of mass at `q = 0` `(eo, e1, e2, e3, ei)`,
/// the masses, the inertias about the centres of mass `(xx, yy, zz, xy, xz, yz)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BodyLanes {
    axis: [[f64; 4]; 6],
    com: [[f64; 4]; 5],
    mass: [f64; 4],
    inertia: [[f64; 4]; 6],
}

impl BodyLanes {
    /// The group's axes at `q = 0`.
    pub(crate) fn axis_rows(&self) -> AxisLanes {
        self.axis
    }

    /// The groups of four bodies of a model (the last one padded with massless bodies).
    pub(crate) fn groups(
        axes: &[Line],
        coms: &[Point],
        masses: &[f64],
        inertias: &[Sym3],
    ) -> Vec<BodyLanes> {
        let n = axes.len();
        (0..n.div_ceil(4))
            .map(|g| {
                let mut b = BodyLanes {
                    axis: [[0.0; 4]; 6],
                    com: [[0.0; 4]; 5],
                    mass: [0.0; 4],
                    inertia: [[0.0; 4]; 6],
                };
                for l in 0..4.min(n - 4 * g) {
                    let i = 4 * g + l;
                    let (a, c, s) = (axes[i].to_array(), coms[i].to_array(), &inertias[i]);
                    for k in 0..6 {
                        b.axis[k][l] = a[k];
                    }
                    for k in 0..5 {
                        b.com[k][l] = c[k];
                    }
                    b.mass[l] = masses[i];
                    let si = [s.xx, s.yy, s.zz, s.xy, s.xz, s.yz];
                    for k in 0..6 {
                        b.inertia[k][l] = si[k];
                    }
                }
                b
            })
            .collect()
    }
}

/// The rows of four lanes, stored as such before they are read back per body.
/// (`black_box` keeps them in memory: without it the compiler forwards every lane to its
/// per-body store and, with no row stored whole, leaves the arithmetic scalar.)
#[inline(always)]
pub(crate) fn lanes_in_memory<const K: usize>(o: [L4; K]) -> [[f64; 4]; K] {
    let mut rows = [[0.0; 4]; K];
    for k in 0..K {
        rows[k] = o[k].0;
    }
    std::hint::black_box(rows)
}

#[inline(always)]
fn mat_vec(r: &[[L4; 3]; 3], v: [L4; 3]) -> [L4; 3] {
    [
        r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
        r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
        r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2],
    ]
}

#[inline(always)]
fn cross(a: [L4; 3], b: [L4; 3]) -> [L4; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The pass over one group of four bodies (`count` of them real): the axes if `AXES`, the
/// centres of mass if `COMS`, the spatial inertias if `INERTIAS` (about `R c + t`), written
/// to the group's entries of `axes`, `coms`, `inertias` (the axes also as rows of four lanes
/// into `axis_rows`, for the CRBA).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn group<const AXES: bool, const COMS: bool, const INERTIAS: bool>(
    p: &MotorLanes,
    b: &BodyLanes,
    count: usize,
    axis_rows: &mut AxisLanes,
    axes: &mut [Line],
    coms: &mut [Point],
    inertias: &mut [SpatialInertia],
) {
    let [s, e12, e13, e23, a1, a2, a3, bb] = [
        L4(p[0]),
        L4(p[1]),
        L4(p[2]),
        L4(p[3]),
        L4(p[4]),
        L4(p[5]),
        L4(p[6]),
        L4(p[7]),
    ];
    let (one, two) = (splat(1.0), splat(2.0));
    // the rotation matrix (rows): quaternion w = s, (x, y, z) = (−e23, e13, −e12)
    let (w, x, y, z) = (s, -e23, e13, -e12);
    let (xx, yy, zz) = (x * x, y * y, z * z);
    let (xy, xz, yz) = (x * y, x * z, y * z);
    let (wx, wy, wz) = (w * x, w * y, w * z);
    let r = [
        [one - two * (yy + zz), two * (xy - wz), two * (xz + wy)],
        [two * (xy + wz), one - two * (xx + zz), two * (yz - wx)],
        [two * (xz - wy), two * (yz + wx), one - two * (xx + yy)],
    ];
    let m2 = splat(-2.0);
    let t = [
        m2 * (s * a1 + e12 * a2 + e13 * a3 + e23 * bb),
        m2 * (-e12 * a1 + s * a2 + e23 * a3 - e13 * bb),
        m2 * (-e13 * a1 - e23 * a2 + s * a3 + e12 * bb),
    ];
    if AXES {
        let a = &b.axis;
        let [l12, l13, l23, l1, l2, l3] =
            [L4(a[0]), L4(a[1]), L4(a[2]), L4(a[3]), L4(a[4]), L4(a[5])];
        let n = mat_vec(&r, [l23, -l13, l12]);
        let rm = mat_vec(&r, [l1, l2, l3]);
        let tn = cross(t, n);
        let o = [
            n[2],
            -n[1],
            n[0],
            rm[0] + tn[0],
            rm[1] + tn[1],
            rm[2] + tn[2],
        ];
        let so = lanes_in_memory(o);
        *axis_rows = so;
        for (l, a) in axes.iter_mut().enumerate().take(count) {
            *a = Line::new(so[0][l], so[1][l], so[2][l], so[3][l], so[4][l], so[5][l]);
        }
    }
    if COMS || INERTIAS {
        let c0 = &b.com;
        let [eo, c1, c2, c3, ei] = [L4(c0[0]), L4(c0[1]), L4(c0[2]), L4(c0[3]), L4(c0[4])];
        let rx = mat_vec(&r, [c1, c2, c3]);
        let c = [rx[0] + t[0] * eo, rx[1] + t[1] * eo, rx[2] + t[2] * eo];
        if COMS {
            let tt = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
            let o = [
                eo,
                c[0],
                c[1],
                c[2],
                ei + (t[0] * rx[0] + t[1] * rx[1] + t[2] * rx[2]) + splat(0.5) * eo * tt,
            ];
            let so = lanes_in_memory(o);
            for (l, p) in coms.iter_mut().enumerate().take(count) {
                *p = Point::new(so[0][l], so[1][l], so[2][l], so[3][l], so[4][l]);
            }
        }
        if INERTIAS {
            // R I_c Rᵀ (Sym3::rotated)
            let i0 = &b.inertia;
            let [ixx, iyy, izz, ixy, ixz, iyz] = [
                L4(i0[0]),
                L4(i0[1]),
                L4(i0[2]),
                L4(i0[3]),
                L4(i0[4]),
                L4(i0[5]),
            ];
            let (l00, l11) = (ixx - izz, iyy - izz);
            let (l20, l21) = (two * ixz, two * iyz);
            let y00 = r[1][0] * l00 + r[1][1] * ixy + r[1][2] * l20;
            let y01 = r[1][0] * ixy + r[1][1] * l11 + r[1][2] * l21;
            let y10 = r[2][0] * l00 + r[2][1] * ixy + r[2][2] * l20;
            let y11 = r[2][0] * ixy + r[2][1] * l11 + r[2][2] * l21;
            let s1 = y00 * r[0][0] + y01 * r[0][1];
            let s2 = y00 * r[1][0] + y01 * r[1][1];
            let s3 = y10 * r[0][0] + y11 * r[0][1];
            let s4 = y10 * r[1][0] + y11 * r[1][1];
            let s5 = y10 * r[2][0] + y11 * r[2][1];
            let v0 = -r[0][0] * iyz + r[0][1] * ixz;
            let v1 = -r[1][0] * iyz + r[1][1] * ixz;
            let v2 = -r[2][0] * iyz + r[2][1] * ixz;
            // moved to the origin (SpatialInertia::from_com)
            let m = L4(b.mass);
            let h = [c[0] * m, c[1] * m, c[2] * m];
            let (hx, hy, hz) = (h[0] * c[0], h[1] * c[1], h[2] * c[2]);
            let o = [
                h[0],
                h[1],
                h[2],
                l00 + l11 - s2 - s5 + izz + (hy + hz),
                s2 + izz + (hx + hz),
                s5 + izz + (hx + hy),
                s1 + v2 - h[0] * c[1],
                s3 - v1 - h[0] * c[2],
                s4 + v0 - h[1] * c[2],
            ];
            let so = lanes_in_memory(o);
            for (l, si) in inertias.iter_mut().enumerate().take(count) {
                *si = SpatialInertia {
                    mass: b.mass[l],
                    h: Vector3::new(so[0][l], so[1][l], so[2][l]),
                    i_o: Sym3 {
                        xx: so[3][l],
                        yy: so[4][l],
                        zz: so[5][l],
                        xy: so[6][l],
                        xz: so[7][l],
                        yz: so[8][l],
                    },
                };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forward_kinematics::{act_line, act_point, motor_action};
    use crate::model::SpatialInertia;
    use nalgebra::{Matrix3, Point3, Vector3};

    /// The group pass against the scalar helpers, for full and partial groups.
    #[test]
    fn group_matches_the_scalar_helpers() {
        let mut rng = crate::rng::Rng::new(7);
        let mut u = |a: f64| a * (2.0 * rng.uniform() - 1.0);
        for n in 1..=9_usize {
            let motors: Vec<Motor> = (0..n)
                .map(|_| {
                    let axis = Vector3::new(u(1.0), u(1.0), u(1.0) + 2.0).normalize();
                    let at = Point3::new(u(0.5), u(0.5), u(0.5));
                    let m = Motor::about_line(&at, &nalgebra::Unit::new_normalize(axis), u(3.0));
                    crate::cga::Translator::from_vector(&Vector3::new(u(1.0), u(1.0), u(1.0))) * m
                })
                .collect();
            let axes0: Vec<Line> = (0..n)
                .map(|_| {
                    let d = Vector3::new(u(1.0), u(1.0), 1.5).normalize();
                    Line::from_point_direction(&Point3::new(u(1.0), u(1.0), u(1.0)), &d)
                })
                .collect();
            let coms0: Vec<Point> = (0..n)
                .map(|_| crate::cga::up(&Point3::new(u(1.0), u(1.0), u(1.0))))
                .collect();
            let masses: Vec<f64> = (0..n).map(|_| 1.0 + u(0.5)).collect();
            let inertias0: Vec<Sym3> = (0..n)
                .map(|_| {
                    let a = Matrix3::from_fn(|_, _| u(0.3));
                    Sym3::from_matrix(&(a * a.transpose() + Matrix3::identity() * 0.1))
                })
                .collect();
            let groups = BodyLanes::groups(&axes0, &coms0, &masses, &inertias0);
            let mut lanes = vec![IDENTITY_LANES; n.div_ceil(4)];
            for (j, m) in motors.iter().enumerate() {
                set_motor(&mut lanes, j, m);
            }
            let mut axes = vec![Line::zero(); n];
            let mut coms = vec![Point::zero(); n];
            let mut inertias = vec![SpatialInertia::default(); n];
            let mut rows = vec![[[0.0; 4]; 6]; n.div_ceil(4)];
            for (g, (p, b)) in lanes.iter().zip(&groups).enumerate() {
                let (from, count) = (4 * g, 4.min(n - 4 * g));
                group::<true, true, true>(
                    p,
                    b,
                    count,
                    &mut rows[g],
                    &mut axes[from..from + count],
                    &mut coms[from..from + count],
                    &mut inertias[from..from + count],
                );
            }
            for i in 0..n {
                let a = motor_action(&motors[i]);
                let close = |x: &[f64], y: &[f64]| {
                    x.iter()
                        .zip(y)
                        .all(|(x, y)| (x - y).abs() <= 1e-13 * (1.0 + y.abs()))
                };
                let want = act_line(&a, &axes0[i]);
                assert!(
                    close(&axes[i].to_array(), &want.to_array()),
                    "axis {i} of {n}"
                );
                let want = act_point(&a, &coms0[i]);
                assert!(
                    close(&coms[i].to_array(), &want.to_array()),
                    "com {i} of {n}"
                );
                let c = want.euclidean_part();
                let want =
                    SpatialInertia::from_com(masses[i], &c, &inertias0[i].rotated(&a.rotation));
                let (got, want) = (inertias[i].matrix(), want.matrix());
                assert!(close(got.as_slice(), want.as_slice()), "inertia {i} of {n}");
            }
        }
    }
}
