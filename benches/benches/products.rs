//! Products of the typed algebra against the dense multivector, hand-written FLOP-minimal
//! references and (with `--features peers`) peer crates.
//!
//! Every group is `group/variant`; the variants are
//!
//! - `typed`: the code `ga::algebra!` generates (cga-robotics' conformal algebra, or the
//!   G(3,0,0) and PGA algebras declared below);
//! - `dense`: the same values as `Dense` multivectors (`to_dense()`), multiplied with `*`;
//! - `hand`: a hand-written reference in its own representation (dual quaternions for motor
//!   composition, quaternions for rotors, a rotation matrix and translation for motor→point,
//!   determinants for the outer-product constructions);
//! - peers, behind the `peers` feature: `clifford` (CGA in its orthonormal `e4² = 1, e5² = −1`
//!   basis — it calls that basis `e4, e5` — and its RGA-convention PGA), `nalgebra`
//!   (`Isometry3`, `UnitDualQuaternion`, `UnitQuaternion`) and `geometric_algebra` (PGA, `f32`
//!   only).
//!
//! Before timing, each group checks that every variant computes the same value (after the
//! change of basis each peer needs) and panics otherwise, so a fast wrong variant can't slip in.
//!
//! `cargo bench -p ga-benches --features peers --bench products`; `-- --test` runs each once.

use cga_robotics::cga;
#[cfg(feature = "peers")]
use cga_robotics::cga::orthonormal;
use criterion::measurement::WallTime;
use criterion::{black_box, criterion_group, BenchmarkGroup, Criterion};
use nalgebra as na;
use std::time::Duration;

#[path = "products/regimes.rs"]
mod regimes;

use regimes::paired;

ga::algebra! {
    /// Euclidean 3D, for rotor composition.
    pub mod g3 {
        basis = (3, 0, 0);
        types {
            Scalar = [1];
            Vector = [e1, e2, e3];
            Bivector = [e23, e31, e12];
            Trivector = [e123];
            #[versor] Rotor = [1, e23, e31, e12];
        }
    }
}

ga::algebra! {
    /// Projective 3D, `e0² = 0`, in the layout `geometric_algebra`'s `ppga3d` uses.
    pub mod pga {
        basis = [e0 = 0, e1 = 1, e2 = 1, e3 = 1];
        types {
            Scalar = [1];
            Vector = [e0, e1, e2, e3];
            Bivector = [e01, e02, e03, e23, e31, e12];
            /// `e123 + x e032 + y e013 + z e021`.
            Point = [e123, e032, e013, e021];
            Pseudoscalar = [e0123];
            #[versor] Motor = [1, e23, e31, e12, e01, e02, e03, e0123];
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Inputs
// ---------------------------------------------------------------------------------------------

/// SplitMix64: random but fixed inputs without a dependency.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[-1, 1)`.
    fn f(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn vec3(&mut self) -> na::Vector3<f64> {
        na::Vector3::new(self.f(), self.f(), self.f())
    }
    fn point(&mut self) -> na::Point3<f64> {
        na::Point3::from(self.vec3())
    }
    fn isometry(&mut self) -> na::Isometry3<f64> {
        let axis = na::Unit::new_normalize(self.vec3() + na::Vector3::new(0.1, 0.0, 0.0));
        let angle = std::f64::consts::PI * self.f();
        na::Isometry3::from_parts(
            na::Translation3::from(self.vec3()),
            na::UnitQuaternion::from_axis_angle(&axis, angle),
        )
    }
}

fn close_tol(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths differ");
    let err = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(
        err < tol,
        "{what}: variants disagree by {err:e}\n  {a:?}\n  {b:?}"
    );
}

fn close(a: &[f64], b: &[f64], what: &str) {
    close_tol(a, b, 1e-9, what);
}

fn close32(a: &[f32], b: &[f32], what: &str) {
    let a: Vec<f64> = a.iter().map(|&x| x as f64).collect();
    let b: Vec<f64> = b.iter().map(|&x| x as f64).collect();
    close_tol(&a, &b, 1e-4, what);
}

fn iso_values(iso: &na::Isometry3<f64>) -> Vec<f64> {
    let q = iso.rotation.quaternion();
    // A unit quaternion and its negative are the same rotation: fix the sign.
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    let t = iso.translation.vector;
    vec![s * q.w, s * q.i, s * q.j, s * q.k, t.x, t.y, t.z]
}

// ---------------------------------------------------------------------------------------------
// Hand-written references
// ---------------------------------------------------------------------------------------------

mod hand {
    use ga::num_traits::Float;

    /// A quaternion `w + x i + y j + z k`.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Quat<T> {
        pub w: T,
        pub x: T,
        pub y: T,
        pub z: T,
    }

    /// The Hamilton product: 16 multiplies, 12 adds.
    #[inline]
    pub fn qmul<T: Float>(a: Quat<T>, b: Quat<T>) -> Quat<T> {
        Quat {
            w: a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            x: a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            y: a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            z: a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
        }
    }

    #[inline]
    fn qadd<T: Float>(a: Quat<T>, b: Quat<T>) -> Quat<T> {
        Quat {
            w: a.w + b.w,
            x: a.x + b.x,
            y: a.y + b.y,
            z: a.z + b.z,
        }
    }

    /// A unit dual quaternion `r + ε d`, `d = ½ t r`.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct DualQuat<T> {
        pub r: Quat<T>,
        pub d: Quat<T>,
    }

    impl DualQuat<f64> {
        pub fn from_isometry(iso: &nalgebra::Isometry3<f64>) -> Self {
            let q = iso.rotation.quaternion();
            let t = iso.translation.vector;
            let r = Quat {
                w: q.w,
                x: q.i,
                y: q.j,
                z: q.k,
            };
            let tq = Quat {
                w: 0.0,
                x: 0.5 * t.x,
                y: 0.5 * t.y,
                z: 0.5 * t.z,
            };
            DualQuat { r, d: qmul(tq, r) }
        }
        pub fn values(&self) -> Vec<f64> {
            let s = if self.r.w < 0.0 { -1.0 } else { 1.0 };
            let t = self.translation();
            vec![
                s * self.r.w,
                s * self.r.x,
                s * self.r.y,
                s * self.r.z,
                t[0],
                t[1],
                t[2],
            ]
        }
    }

    impl<T: Float> DualQuat<T> {
        pub fn cast<U: Float>(self) -> DualQuat<U> {
            let c = |q: Quat<T>| Quat {
                w: U::from(q.w).unwrap(),
                x: U::from(q.x).unwrap(),
                y: U::from(q.y).unwrap(),
                z: U::from(q.z).unwrap(),
            };
            DualQuat {
                r: c(self.r),
                d: c(self.d),
            }
        }

        /// `t = 2 d r*` (vector part): 12 multiplies once the conjugate is folded in.
        #[inline]
        pub fn translation(&self) -> [T; 3] {
            let (r, d) = (self.r, self.d);
            let two = T::one() + T::one();
            [
                two * (-d.w * r.x + d.x * r.w - d.y * r.z + d.z * r.y),
                two * (-d.w * r.y + d.x * r.z + d.y * r.w - d.z * r.x),
                two * (-d.w * r.z - d.x * r.y + d.y * r.x + d.z * r.w),
            ]
        }
    }

    /// The dual-quaternion product `(a.r b.r, a.r b.d + a.d b.r)`: 48 multiplies, 40 adds.
    #[inline]
    pub fn dq_mul<T: Float>(a: DualQuat<T>, b: DualQuat<T>) -> DualQuat<T> {
        DualQuat {
            r: qmul(a.r, b.r),
            d: qadd(qmul(a.r, b.d), qmul(a.d, b.r)),
        }
    }

    /// Rotates `p` by the unit quaternion `q` (`p + 2w (u × p) + 2 u × (u × p)` in the
    /// 15-multiply form) and adds the dual quaternion's translation (12 more).
    #[inline]
    pub fn dq_transform<T: Float>(m: &DualQuat<T>, p: [T; 3]) -> [T; 3] {
        let q = m.r;
        let two = T::one() + T::one();
        let tx = two * (q.y * p[2] - q.z * p[1]);
        let ty = two * (q.z * p[0] - q.x * p[2]);
        let tz = two * (q.x * p[1] - q.y * p[0]);
        let t = m.translation();
        [
            p[0] + q.w * tx + (q.y * tz - q.z * ty) + t[0],
            p[1] + q.w * ty + (q.z * tx - q.x * tz) + t[1],
            p[2] + q.w * tz + (q.x * ty - q.y * tx) + t[2],
        ]
    }

    /// A rigid motion as a rotation matrix and a translation.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Frame<T> {
        pub r: [[T; 3]; 3],
        pub t: [T; 3],
    }

    impl Frame<f64> {
        pub fn from_isometry(iso: &nalgebra::Isometry3<f64>) -> Self {
            let m = iso.rotation.to_rotation_matrix();
            let m = m.matrix();
            let t = iso.translation.vector;
            Frame {
                r: [
                    [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
                    [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
                    [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
                ],
                t: [t.x, t.y, t.z],
            }
        }
    }

    impl<T: Float> Frame<T> {
        pub fn cast<U: Float>(self) -> Frame<U> {
            let c = |x: T| U::from(x).unwrap();
            Frame {
                r: self.r.map(|row| row.map(c)),
                t: self.t.map(c),
            }
        }
    }

    #[inline]
    fn rot<T: Float>(r: &[[T; 3]; 3], p: [T; 3]) -> [T; 3] {
        [
            r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2],
            r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2],
            r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2],
        ]
    }

    /// `R p + t`: 9 multiplies, 9 adds.
    #[inline]
    pub fn transform<T: Float>(f: &Frame<T>, p: [T; 3]) -> [T; 3] {
        let x = rot(&f.r, p);
        [x[0] + f.t[0], x[1] + f.t[1], x[2] + f.t[2]]
    }

    /// A Plücker line `(n, m)`, `m = a × n`, moved: `(R n, R m + t × R n)`: 24 multiplies.
    #[inline]
    pub fn transform_line<T: Float>(f: &Frame<T>, n: [T; 3], m: [T; 3]) -> ([T; 3], [T; 3]) {
        let rn = rot(&f.r, n);
        let rm = rot(&f.r, m);
        let t = f.t;
        (
            rn,
            [
                rm[0] + t[1] * rn[2] - t[2] * rn[1],
                rm[1] + t[2] * rn[0] - t[0] * rn[2],
                rm[2] + t[0] * rn[1] - t[1] * rn[0],
            ],
        )
    }

    // Outer products of conformal points in the null basis `eo, e1, e2, e3, ei` (indices
    // 0..5), every blade in increasing index order as cga-robotics declares them. Written out
    // term by term: every index is a constant.

    /// `x_i y_j − x_j y_i`.
    macro_rules! det2 {
        ($x:ident, $y:ident, $i:literal, $j:literal) => {
            $x[$i] * $y[$j] - $x[$j] * $y[$i]
        };
    }

    /// `X ∧ Y` in `PointPair`'s order (eo1, eo2, eo3, eoi, e12, e13, e23, e1i, e2i, e3i): ten
    /// 2×2 determinants, 20 multiplies.
    #[inline]
    pub fn point_pair(x: [f64; 5], y: [f64; 5]) -> [f64; 10] {
        [
            det2!(x, y, 0, 1),
            det2!(x, y, 0, 2),
            det2!(x, y, 0, 3),
            det2!(x, y, 0, 4),
            det2!(x, y, 1, 2),
            det2!(x, y, 1, 3),
            det2!(x, y, 2, 3),
            det2!(x, y, 1, 4),
            det2!(x, y, 2, 4),
            det2!(x, y, 3, 4),
        ]
    }

    /// `X ∧ Y ∧ ei`: only the blades with `ei` survive, each a coefficient of the pair: six
    /// 2×2 determinants, 12 multiplies. In `Circle`'s order (eo12, eo13, eo23, eo1i, eo2i,
    /// eo3i, e123, e12i, e13i, e23i).
    #[inline]
    pub fn line(x: [f64; 5], y: [f64; 5]) -> [f64; 10] {
        [
            0.0,
            0.0,
            0.0,
            det2!(x, y, 0, 1),
            det2!(x, y, 0, 2),
            det2!(x, y, 0, 3),
            0.0,
            det2!(x, y, 1, 2),
            det2!(x, y, 1, 3),
            det2!(x, y, 2, 3),
        ]
    }

    /// `X ∧ Y ∧ Z`: the pair `P`, then `P_ij z_k − P_ik z_j + P_jk z_i` per blade: 50 multiplies.
    #[inline]
    pub fn circle(x: [f64; 5], y: [f64; 5], z: [f64; 5]) -> [f64; 10] {
        let [o1, o2, o3, oi, p12, p13, p23, p1i, p2i, p3i] = point_pair(x, y);
        [
            o1 * z[2] - o2 * z[1] + p12 * z[0],
            o1 * z[3] - o3 * z[1] + p13 * z[0],
            o2 * z[3] - o3 * z[2] + p23 * z[0],
            o1 * z[4] - oi * z[1] + p1i * z[0],
            o2 * z[4] - oi * z[2] + p2i * z[0],
            o3 * z[4] - oi * z[3] + p3i * z[0],
            p12 * z[3] - p13 * z[2] + p23 * z[1],
            p12 * z[4] - p1i * z[2] + p2i * z[1],
            p13 * z[4] - p1i * z[3] + p3i * z[1],
            p23 * z[4] - p2i * z[3] + p3i * z[2],
        ]
    }

    /// `W ∧ X ∧ Y ∧ Z`: the circle `C`, then `C_ijk z_l − C_ijl z_k + C_ikl z_j − C_jkl z_i`
    /// per blade (eo123, eo12i, eo13i, eo23i, e123i): 70 multiplies.
    #[inline]
    pub fn sphere(w: [f64; 5], x: [f64; 5], y: [f64; 5], z: [f64; 5]) -> [f64; 5] {
        let [o12, o13, o23, o1i, o2i, o3i, c123, c12i, c13i, c23i] = circle(w, x, y);
        [
            o12 * z[3] - o13 * z[2] + o23 * z[1] - c123 * z[0],
            o12 * z[4] - o1i * z[2] + o2i * z[1] - c12i * z[0],
            o13 * z[4] - o1i * z[3] + o3i * z[1] - c13i * z[0],
            o23 * z[4] - o2i * z[3] + o3i * z[2] - c23i * z[0],
            c123 * z[4] - c12i * z[3] + c13i * z[2] - c23i * z[1],
        ]
    }
}

// ---------------------------------------------------------------------------------------------
// Conversions to the peers' layouts
// ---------------------------------------------------------------------------------------------

/// PGA motor `T R` of an isometry: `T = 1 − ½ t·e0`, `R = cos(θ/2) − sin(θ/2) n I`.
fn pga_motor(iso: &na::Isometry3<f64>) -> pga::Motor {
    let (axis, angle) = iso
        .rotation
        .axis_angle()
        .unwrap_or((na::Vector3::z_axis(), 0.0));
    let (s, c) = (0.5 * angle).sin_cos();
    let r = pga::Motor::new(c, -s * axis.x, -s * axis.y, -s * axis.z, 0.0, 0.0, 0.0, 0.0);
    let t = iso.translation.vector;
    let tr = pga::Motor::new(1.0, 0.0, 0.0, 0.0, -0.5 * t.x, -0.5 * t.y, -0.5 * t.z, 0.0);
    tr * r
}

fn pga_point(p: &na::Point3<f64>) -> pga::Point {
    pga::Point::new(1.0, p.x, p.y, p.z)
}

fn pga_down(p: pga::Point) -> Vec<f64> {
    vec![p.e032 / p.e123, p.e013 / p.e123, p.e021 / p.e123]
}

fn g3_rotor(q: &na::UnitQuaternion<f64>) -> g3::Rotor {
    // i ↔ −e23, j ↔ −e31, k ↔ −e12.
    g3::Rotor::new(q.w, -q.i, -q.j, -q.k)
}

fn quat(q: &na::UnitQuaternion<f64>) -> hand::Quat<f64> {
    hand::Quat {
        w: q.w,
        x: q.i,
        y: q.j,
        z: q.k,
    }
}

fn arr<const N: usize, T: Copy, U>(a: [T; N], f: impl Fn(T) -> U) -> [U; N] {
    a.map(f)
}

fn cga_values(m: cga::Motor) -> Vec<f64> {
    iso_values(&m.to_isometry())
}

#[cfg(feature = "peers")]
mod peers {
    //! `clifford`'s conformal types store coefficients by orthonormal-basis bitmask
    //! (`e1 = 1, …, e4 = 8, e5 = 16`, `e4² = 1`, `e5² = −1`): the layout of
    //! `cga_robotics::cga::orthonormal::Dense`, reached from the null basis by `from_null`.
    use super::*;
    use clifford::specialized::conformal::dim3 as ccga;
    use clifford::specialized::euclidean::dim3 as ce3;
    use clifford::specialized::projective::dim3 as cpga;

    pub type OrthoDense = orthonormal::Dense;

    fn ortho<T: Into<cga::Dense>>(x: T) -> OrthoDense {
        orthonormal::from_null(&x.into())
    }

    pub fn motor<T: clifford::scalar::Float>(
        m: cga::Motor,
        c: impl Fn(f64) -> T,
    ) -> ccga::Motor<T> {
        let d = ortho(m).coeffs;
        ccga::Motor::new_unchecked(
            c(d[0]),
            c(d[3]),
            c(d[5]),
            c(d[6]),
            c(d[9]),
            c(d[10]),
            c(d[12]),
            c(d[17]),
            c(d[18]),
            c(d[20]),
            c(d[24]),
            c(d[15]),
            c(d[23]),
            c(d[27]),
            c(d[29]),
            c(d[30]),
        )
    }

    pub fn motor_dense<T: clifford::scalar::Float>(m: &ccga::Motor<T>) -> cga::Dense {
        let mut d = OrthoDense::zero();
        let f = |x: T| x.to_f64().unwrap();
        for (k, v) in [
            (0, m.s()),
            (3, m.mx()),
            (5, m.my()),
            (6, m.mz()),
            (9, m.vx()),
            (10, m.vy()),
            (12, m.vz()),
            (17, m.px()),
            (18, m.py()),
            (20, m.pz()),
            (24, m.pw()),
            (15, m.u()),
            (23, m.sx()),
            (27, m.sy()),
            (29, m.sz()),
            (30, m.sw()),
        ] {
            d.coeffs[k] = f(v);
        }
        orthonormal::to_null(&d)
    }

    pub fn point<T: clifford::scalar::Float>(
        x: cga::Point,
        c: impl Fn(f64) -> T,
    ) -> ccga::RoundPoint<T> {
        let d = ortho(x).coeffs;
        ccga::RoundPoint::new_unchecked(c(d[1]), c(d[2]), c(d[4]), c(d[8]), c(d[16]))
    }

    pub fn point_dense<T: clifford::scalar::Float>(p: &ccga::RoundPoint<T>) -> cga::Dense {
        let mut d = OrthoDense::zero();
        let f = |x: T| x.to_f64().unwrap();
        for (k, v) in [(1, p.x()), (2, p.y()), (4, p.z()), (8, p.w()), (16, p.u())] {
            d.coeffs[k] = f(v);
        }
        orthonormal::to_null(&d)
    }

    /// A dual (bivector) line as clifford's general bivector, `Dipole`.
    pub fn line(l: cga::Line) -> ccga::Dipole<f64> {
        let d = ortho(l).coeffs;
        ccga::Dipole::new_unchecked(
            d[3], d[5], d[6], d[9], d[10], d[12], d[17], d[18], d[20], d[24],
        )
    }

    pub fn dipole_dense(p: &ccga::Dipole<f64>) -> cga::Dense {
        let mut d = OrthoDense::zero();
        for (k, v) in [
            (3, p.mx()),
            (5, p.my()),
            (6, p.mz()),
            (9, p.vx()),
            (10, p.vy()),
            (12, p.vz()),
            (17, p.px()),
            (18, p.py()),
            (20, p.pz()),
            (24, p.pw()),
        ] {
            d.coeffs[k] = v;
        }
        orthonormal::to_null(&d)
    }

    pub fn circle_dense(p: &ccga::Circle<f64>) -> cga::Dense {
        let mut d = OrthoDense::zero();
        for (k, v) in [
            (7, p.gw()),
            (11, p.gz()),
            (13, p.gy()),
            (14, p.gx()),
            (19, p.mz()),
            (21, p.my()),
            (22, p.mx()),
            (25, p.vx()),
            (26, p.vy()),
            (28, p.vz()),
        ] {
            d.coeffs[k] = v;
        }
        orthonormal::to_null(&d)
    }

    pub fn sphere_dense(p: &ccga::Sphere<f64>) -> cga::Dense {
        let mut d = OrthoDense::zero();
        for (k, v) in [
            (15, p.u()),
            (23, p.x()),
            (27, p.y()),
            (29, p.z()),
            (30, p.w()),
        ] {
            d.coeffs[k] = v;
        }
        orthonormal::to_null(&d)
    }

    pub fn rotor<T: clifford::scalar::Float>(r: g3::Rotor, c: impl Fn(f64) -> T) -> ce3::Rotor<T> {
        // e31 = −e13.
        ce3::Rotor::new_unchecked(c(r.scalar), c(r.e12), c(-r.e31), c(r.e23))
    }

    pub fn rotor_values<T: clifford::scalar::Float>(r: &ce3::Rotor<T>) -> Vec<f64> {
        let f = |x: T| x.to_f64().unwrap();
        vec![f(r.s()), f(r.rx()), -f(r.ry()), f(r.rz())]
    }

    /// clifford's RGA-convention PGA motor of an isometry (its own constructors).
    pub fn pga_motor<T: clifford::scalar::Float>(
        iso: &na::Isometry3<f64>,
        c: impl Fn(f64) -> T,
    ) -> cpga::Motor<T> {
        let (axis, angle) = iso
            .rotation
            .axis_angle()
            .unwrap_or((na::Vector3::z_axis(), 0.0));
        let t = iso.translation.vector;
        let r = cpga::Motor::from_axis_angle(
            &ce3::Vector::new(c(axis.x), c(axis.y), c(axis.z)),
            c(angle),
        );
        let tr = cpga::Motor::from_translation(c(t.x), c(t.y), c(t.z));
        clifford::ops::Versor::compose(&tr, &r)
    }

    pub fn pga_point<T: clifford::scalar::Float>(
        p: &na::Point3<f64>,
        c: impl Fn(f64) -> T,
    ) -> cpga::Point<T> {
        cpga::Point::from_cartesian(c(p.x), c(p.y), c(p.z))
    }

    pub fn pga_point_values<T: clifford::scalar::Float>(p: &cpga::Point<T>) -> Vec<f64> {
        let (x, y, z) = p.to_cartesian().expect("finite point");
        vec![
            x.to_f64().unwrap(),
            y.to_f64().unwrap(),
            z.to_f64().unwrap(),
        ]
    }

    // geometric_algebra's ppga3d: Motor (1, e23, −e13, e12, e0123, e01, e02, e03),
    // Point (e123, −e023, e013, −e012): the blades of `pga` above.
    pub fn ga_motor(m: pga::Motor) -> geometric_algebra::ppga3d::Motor {
        let c = |x: f64| x as f32;
        geometric_algebra::ppga3d::Motor::new(
            c(m.scalar),
            c(m.e23),
            c(m.e31),
            c(m.e12),
            c(m.e0123),
            c(m.e01),
            c(m.e02),
            c(m.e03),
        )
    }

    pub fn ga_motor_values(m: geometric_algebra::ppga3d::Motor) -> Vec<f32> {
        let a: [f32; 8] = (0..8).map(|i| m[i]).collect::<Vec<_>>().try_into().unwrap();
        vec![a[0], a[1], a[2], a[3], a[5], a[6], a[7], a[4]]
    }

    pub fn ga_point(p: pga::Point) -> geometric_algebra::ppga3d::Point {
        let c = |x: f64| x as f32;
        geometric_algebra::ppga3d::Point::new(c(p.e123), c(p.e032), c(p.e013), c(p.e021))
    }

    pub fn ga_point_values(p: geometric_algebra::ppga3d::Point) -> Vec<f32> {
        vec![p[1] / p[0], p[2] / p[0], p[3] / p[0]]
    }
}

// ---------------------------------------------------------------------------------------------
// Benchmarks
// ---------------------------------------------------------------------------------------------

fn run<I: Copy, O>(g: &mut BenchmarkGroup<'_, WallTime>, name: &str, input: I, f: impl Fn(I) -> O) {
    g.bench_function(name, |b| b.iter(|| f(black_box(input))));
}

fn motor_motor(c: &mut Criterion) {
    let mut rng = Rng(0x6d6d);
    let (ia, ib) = (rng.isometry(), rng.isometry());
    let (ma, mb) = (
        cga::Motor::from_isometry(&ia),
        cga::Motor::from_isometry(&ib),
    );
    let (da, db) = (ma.to_dense(), mb.to_dense());
    let (ha, hb) = (
        hand::DualQuat::from_isometry(&ia),
        hand::DualQuat::from_isometry(&ib),
    );
    let expect = iso_values(&(ia * ib));
    close(&cga_values(ma * mb), &expect, "motor_motor typed");
    close(
        &cga_values(cga::Motor::from_dense(da * db)),
        &expect,
        "motor_motor dense",
    );
    close(&hand::dq_mul(ha, hb).values(), &expect, "motor_motor hand");

    let mut g = c.benchmark_group("motor_motor");
    run(&mut g, "typed", (ma, mb), |(a, b)| a * b);
    run(&mut g, "hand", (ha, hb), |(a, b)| hand::dq_mul(a, b));
    run(&mut g, "dense", (da, db), |(a, b)| a * b);
    #[cfg(feature = "peers")]
    {
        let (ca, cb) = (peers::motor(ma, |x| x), peers::motor(mb, |x| x));
        close(
            &cga_values(cga::Motor::from_dense(peers::motor_dense(&(ca * cb)))),
            &expect,
            "motor_motor clifford",
        );
        run(&mut g, "clifford", (ca, cb), |(a, b)| a * b);
        let (na_a, na_b) = (
            na::UnitDualQuaternion::from_isometry(&ia),
            na::UnitDualQuaternion::from_isometry(&ib),
        );
        close(
            &iso_values(&(na_a * na_b).to_isometry()),
            &expect,
            "motor_motor nalgebra_dq",
        );
        run(&mut g, "nalgebra_dq", (na_a, na_b), |(a, b)| a * b);
        run(&mut g, "nalgebra_iso", (ia, ib), |(a, b)| a * b);
    }
    g.finish();

    // f32: the same values rounded.
    let to32 =
        |m: cga::Motor| cga::algebra::Motor::<f32>::from_array(arr(m.to_array(), |x| x as f32));
    let (ma32, mb32) = (to32(ma), to32(mb));
    let (da32, db32) = (ma32.to_dense(), mb32.to_dense());
    let (ha32, hb32) = (ha.cast::<f32>(), hb.cast::<f32>());
    let typed32 = (ma32 * mb32).to_array();
    close32(
        &typed32,
        &arr((ma * mb).to_array(), |x| x as f32),
        "motor_motor_f32 typed",
    );
    close32(
        &cga::algebra::Motor::from_dense(da32 * db32).to_array(),
        &typed32,
        "motor_motor_f32 dense",
    );
    let mut g = c.benchmark_group("motor_motor_f32");
    run(&mut g, "typed", (ma32, mb32), |(a, b)| a * b);
    run(&mut g, "hand", (ha32, hb32), |(a, b)| hand::dq_mul(a, b));
    run(&mut g, "dense", (da32, db32), |(a, b)| a * b);
    #[cfg(feature = "peers")]
    {
        let (ca, cb) = (
            peers::motor(ma, |x| x as f32),
            peers::motor(mb, |x| x as f32),
        );
        close_tol(
            &cga_values(cga::Motor::from_dense(peers::motor_dense(&(ca * cb)))),
            &expect,
            1e-4,
            "motor_motor_f32 clifford",
        );
        run(&mut g, "clifford", (ca, cb), |(a, b)| a * b);
        let (na_a, na_b) = (
            na::UnitDualQuaternion::<f32>::from_isometry(&ia.cast::<f32>()),
            na::UnitDualQuaternion::<f32>::from_isometry(&ib.cast::<f32>()),
        );
        run(&mut g, "nalgebra_dq", (na_a, na_b), |(a, b)| a * b);
    }
    g.finish();
}

fn motor_point(c: &mut Criterion) {
    let mut rng = Rng(0x6d70);
    let iso = rng.isometry();
    let p = rng.point();
    let m = cga::Motor::from_isometry(&iso);
    let x = cga::up(&p);
    let (dm, dx) = (m.to_dense(), x.to_dense());
    let frame = hand::Frame::from_isometry(&iso);
    let dq = hand::DualQuat::from_isometry(&iso);
    let pa = [p.x, p.y, p.z];
    let expect: Vec<f64> = (iso * p).coords.iter().copied().collect();
    let down =
        |x: cga::Point| -> Vec<f64> { cga::down(x).unwrap().coords.iter().copied().collect() };
    close(&down(m >> x), &expect, "motor_point typed");
    close(
        &down(cga::Point::from_dense(dm.sandwich(&dx))),
        &expect,
        "motor_point dense",
    );
    close(&hand::transform(&frame, pa), &expect, "motor_point hand");
    close(&hand::dq_transform(&dq, pa), &expect, "motor_point hand_dq");

    let mut g = c.benchmark_group("motor_point");
    run(&mut g, "typed", (m, x), |(m, x)| m >> x);
    run(&mut g, "typed_euclidean", (m, p), |(m, p)| {
        cga::down(m >> cga::up(&p))
    });
    run(&mut g, "hand", (frame, pa), |(f, p)| hand::transform(&f, p));
    run(&mut g, "hand_dq", (dq, pa), |(m, p)| {
        hand::dq_transform(&m, p)
    });
    run(&mut g, "dense", (dm, dx), |(m, x)| m.sandwich(&x));
    #[cfg(feature = "peers")]
    {
        use clifford::ops::Sandwich;
        let (cm, cx) = (peers::motor(m, |x| x), peers::point(x, |x| x));
        close(
            &down(cga::Point::from_dense(peers::point_dense(
                &cm.sandwich(&cx),
            ))),
            &expect,
            "motor_point clifford",
        );
        run(&mut g, "clifford", (cm, cx), |(m, x)| m.sandwich(&x));
        let ndq = na::UnitDualQuaternion::from_isometry(&iso);
        close(
            &ndq.transform_point(&p)
                .coords
                .iter()
                .copied()
                .collect::<Vec<_>>(),
            &expect,
            "motor_point nalgebra_dq",
        );
        run(&mut g, "nalgebra_dq", (ndq, p), |(m, p)| {
            m.transform_point(&p)
        });
        run(&mut g, "nalgebra_iso", (iso, p), |(m, p)| m * p);
    }
    g.finish();

    let m32 = cga::algebra::Motor::<f32>::from_array(arr(m.to_array(), |x| x as f32));
    let x32 = cga::algebra::Point::<f32>::from_array(arr(x.to_array(), |x| x as f32));
    let (dm32, dx32) = (m32.to_dense(), x32.to_dense());
    let (frame32, dq32) = (frame.cast::<f32>(), dq.cast::<f32>());
    let pa32 = arr(pa, |x| x as f32);
    close32(
        &(m32 >> x32).to_array(),
        &arr((m >> x).to_array(), |x| x as f32),
        "motor_point_f32 typed",
    );
    let mut g = c.benchmark_group("motor_point_f32");
    run(&mut g, "typed", (m32, x32), |(m, x)| m >> x);
    run(&mut g, "hand", (frame32, pa32), |(f, p)| {
        hand::transform(&f, p)
    });
    run(&mut g, "hand_dq", (dq32, pa32), |(m, p)| {
        hand::dq_transform(&m, p)
    });
    run(&mut g, "dense", (dm32, dx32), |(m, x)| m.sandwich(&x));
    #[cfg(feature = "peers")]
    {
        use clifford::ops::Sandwich;
        let (cm, cx) = (peers::motor(m, |x| x as f32), peers::point(x, |x| x as f32));
        run(&mut g, "clifford", (cm, cx), |(m, x)| m.sandwich(&x));
        let ndq = na::UnitDualQuaternion::<f32>::from_isometry(&iso.cast::<f32>());
        run(&mut g, "nalgebra_dq", (ndq, p.cast::<f32>()), |(m, p)| {
            m.transform_point(&p)
        });
        run(
            &mut g,
            "nalgebra_iso",
            (iso.cast::<f32>(), p.cast::<f32>()),
            |(m, p)| m * p,
        );
    }
    g.finish();
}

fn motor_line(c: &mut Criterion) {
    let mut rng = Rng(0x6d6c);
    let iso = rng.isometry();
    let (a, dir) = (rng.point(), na::Unit::new_normalize(rng.vec3()));
    let m = cga::Motor::from_isometry(&iso);
    let l = cga::Line::from_point_direction(&a, &dir);
    let (dm, dl) = (m.to_dense(), l.to_dense());
    let frame = hand::Frame::from_isometry(&iso);
    let (n, mo) = (dir.into_inner(), a.coords.cross(&dir));
    let (n, mo) = ([n.x, n.y, n.z], [mo.x, mo.y, mo.z]);
    let expect_line = cga::Line::from_point_direction(&(iso * a), &(iso.rotation * dir));
    let expect = expect_line.to_array().to_vec();
    close(&(m >> l).to_array(), &expect, "motor_line typed");
    close(
        &cga::Line::from_dense(dm.sandwich(&dl)).to_array(),
        &expect,
        "motor_line dense",
    );
    let (hn, hm) = hand::transform_line(&frame, n, mo);
    let hl = cga::Line::from_point_direction(&na::Point3::origin(), &na::Vector3::from(hn));
    let hl = cga::Line::new(hl.e12, hl.e13, hl.e23, hm[0], hm[1], hm[2]);
    close(&hl.to_array(), &expect, "motor_line hand");

    let mut g = c.benchmark_group("motor_line");
    run(&mut g, "typed", (m, l), |(m, l)| m >> l);
    run(&mut g, "hand", (frame, n, mo), |(f, n, m)| {
        hand::transform_line(&f, n, m)
    });
    run(&mut g, "dense", (dm, dl), |(m, l)| m.sandwich(&l));
    #[cfg(feature = "peers")]
    {
        use clifford::ops::Sandwich;
        let (cm, cl) = (peers::motor(m, |x| x), peers::line(l));
        close(
            &cga::Line::from_dense(peers::dipole_dense(&cm.sandwich(&cl))).to_array(),
            &expect,
            "motor_line clifford",
        );
        run(&mut g, "clifford", (cm, cl), |(m, l)| m.sandwich(&l));
    }
    g.finish();
}

fn constructions(c: &mut Criterion) {
    let mut rng = Rng(0x636f);
    let pts: Vec<cga::Point> = (0..4).map(|_| cga::up(&rng.point())).collect();
    let (w, x, y, z) = (pts[0], pts[1], pts[2], pts[3]);
    let ei = cga::Point::new(0.0, 0.0, 0.0, 0.0, 1.0);
    let d: Vec<cga::Dense> = pts.iter().map(|p| p.to_dense()).collect();
    let dei = ei.to_dense();
    let h: Vec<[f64; 5]> = pts.iter().map(|p| p.to_array()).collect();
    let (hw, hx, hy, hz) = (h[0], h[1], h[2], h[3]);

    // Expected values from the dense outer product.
    let e_pp = cga::PointPair::from_dense(d[1] ^ d[2]).to_array().to_vec();
    let e_line = cga::Circle::from_dense(d[1] ^ d[2] ^ dei)
        .to_array()
        .to_vec();
    let e_circle = cga::Circle::from_dense(d[1] ^ d[2] ^ d[3])
        .to_array()
        .to_vec();
    let e_sphere = cga::Sphere::from_dense(d[0] ^ d[1] ^ d[2] ^ d[3])
        .to_array()
        .to_vec();
    close(&(x ^ y).to_array(), &e_pp, "point_pair typed");
    close(&hand::point_pair(hx, hy), &e_pp, "point_pair hand");
    close(&(x ^ y ^ ei).to_array(), &e_line, "line typed");
    close(&hand::line(hx, hy), &e_line, "line hand");
    close(&(x ^ y ^ z).to_array(), &e_circle, "circle typed");
    close(&hand::circle(hx, hy, hz), &e_circle, "circle hand");
    close(&(w ^ x ^ y ^ z).to_array(), &e_sphere, "sphere typed");
    close(&hand::sphere(hw, hx, hy, hz), &e_sphere, "sphere hand");

    #[cfg(feature = "peers")]
    use clifford::ops::Wedge;
    #[cfg(feature = "peers")]
    let (cw, cx, cy, cz, cei) = (
        peers::point(w, |v| v),
        peers::point(x, |v| v),
        peers::point(y, |v| v),
        peers::point(z, |v| v),
        peers::point(ei, |v| v),
    );

    let mut g = c.benchmark_group("point_pair");
    run(&mut g, "typed", (x, y), |(x, y)| x ^ y);
    run(&mut g, "hand", (hx, hy), |(x, y)| hand::point_pair(x, y));
    run(&mut g, "dense", (d[1], d[2]), |(x, y)| x ^ y);
    #[cfg(feature = "peers")]
    {
        close(
            &cga::PointPair::from_dense(peers::dipole_dense(&cx.wedge(&cy))).to_array(),
            &e_pp,
            "point_pair clifford",
        );
        run(&mut g, "clifford", (cx, cy), |(x, y)| x.wedge(&y));
    }
    g.finish();

    let mut g = c.benchmark_group("line_outer");
    run(&mut g, "typed", (x, y, ei), |(x, y, e)| x ^ y ^ e);
    run(&mut g, "hand", (hx, hy), |(x, y)| hand::line(x, y));
    run(&mut g, "dense", (d[1], d[2], dei), |(x, y, e)| x ^ y ^ e);
    #[cfg(feature = "peers")]
    {
        close(
            &cga::Circle::from_dense(peers::circle_dense(&cx.wedge(&cy).wedge(&cei))).to_array(),
            &e_line,
            "line clifford",
        );
        run(&mut g, "clifford", (cx, cy, cei), |(x, y, e)| {
            x.wedge(&y).wedge(&e)
        });
    }
    g.finish();

    let mut g = c.benchmark_group("circle");
    run(&mut g, "typed", (x, y, z), |(x, y, z)| x ^ y ^ z);
    run(&mut g, "hand", (hx, hy, hz), |(x, y, z)| {
        hand::circle(x, y, z)
    });
    run(&mut g, "dense", (d[1], d[2], d[3]), |(x, y, z)| x ^ y ^ z);
    #[cfg(feature = "peers")]
    {
        close(
            &cga::Circle::from_dense(peers::circle_dense(&cx.wedge(&cy).wedge(&cz))).to_array(),
            &e_circle,
            "circle clifford",
        );
        run(&mut g, "clifford", (cx, cy, cz), |(x, y, z)| {
            x.wedge(&y).wedge(&z)
        });
    }
    g.finish();

    let mut g = c.benchmark_group("sphere");
    run(&mut g, "typed", (w, x, y, z), |(w, x, y, z)| w ^ x ^ y ^ z);
    run(&mut g, "hand", (hw, hx, hy, hz), |(w, x, y, z)| {
        hand::sphere(w, x, y, z)
    });
    run(&mut g, "dense", (d[0], d[1], d[2], d[3]), |(w, x, y, z)| {
        w ^ x ^ y ^ z
    });
    #[cfg(feature = "peers")]
    {
        close(
            &cga::Sphere::from_dense(peers::sphere_dense(&cw.wedge(&cx).wedge(&cy).wedge(&cz)))
                .to_array(),
            &e_sphere,
            "sphere clifford",
        );
        run(&mut g, "clifford", (cw, cx, cy, cz), |(w, x, y, z)| {
            w.wedge(&x).wedge(&y).wedge(&z)
        });
    }
    g.finish();
}

fn rotor_rotor(c: &mut Criterion) {
    let mut rng = Rng(0x7272);
    let (qa, qb) = (rng.isometry().rotation, rng.isometry().rotation);
    let (ra, rb) = (g3_rotor(&qa), g3_rotor(&qb));
    let (da, db) = (ra.to_dense(), rb.to_dense());
    let (ha, hb) = (quat(&qa), quat(&qb));
    let expect = g3_rotor(&(qa * qb)).to_array().to_vec();
    close(&(ra * rb).to_array(), &expect, "rotor_rotor typed");
    close(
        &g3::Rotor::from_dense(da * db).to_array(),
        &expect,
        "rotor_rotor dense",
    );
    let hq = hand::qmul(ha, hb);
    close(&[hq.w, -hq.x, -hq.y, -hq.z], &expect, "rotor_rotor hand");

    let mut g = c.benchmark_group("rotor_rotor");
    run(&mut g, "typed", (ra, rb), |(a, b)| a * b);
    run(&mut g, "hand", (ha, hb), |(a, b)| hand::qmul(a, b));
    run(&mut g, "dense", (da, db), |(a, b)| a * b);
    #[cfg(feature = "peers")]
    {
        let (ca, cb) = (peers::rotor(ra, |x| x), peers::rotor(rb, |x| x));
        close(
            &peers::rotor_values(&(ca * cb)),
            &expect,
            "rotor_rotor clifford",
        );
        run(&mut g, "clifford", (ca, cb), |(a, b)| a * b);
        run(&mut g, "nalgebra", (qa, qb), |(a, b)| a * b);
    }
    g.finish();

    let to32 = |r: g3::Rotor| g3::Rotor::<f32>::from_array(arr(r.to_array(), |x| x as f32));
    let (ra32, rb32) = (to32(ra), to32(rb));
    let h32 = |q: hand::Quat<f64>| hand::Quat {
        w: q.w as f32,
        x: q.x as f32,
        y: q.y as f32,
        z: q.z as f32,
    };
    let mut g = c.benchmark_group("rotor_rotor_f32");
    run(&mut g, "typed", (ra32, rb32), |(a, b)| a * b);
    run(&mut g, "hand", (h32(ha), h32(hb)), |(a, b)| {
        hand::qmul(a, b)
    });
    run(
        &mut g,
        "dense",
        (ra32.to_dense(), rb32.to_dense()),
        |(a, b)| a * b,
    );
    #[cfg(feature = "peers")]
    {
        let (ca, cb) = (
            peers::rotor(ra, |x| x as f32),
            peers::rotor(rb, |x| x as f32),
        );
        run(&mut g, "clifford", (ca, cb), |(a, b)| a * b);
        run(
            &mut g,
            "nalgebra",
            (qa.cast::<f32>(), qb.cast::<f32>()),
            |(a, b)| a * b,
        );
    }
    g.finish();
}

fn pga_products(c: &mut Criterion) {
    let mut rng = Rng(0x7067);
    let (ia, ib) = (rng.isometry(), rng.isometry());
    let p = rng.point();
    let (ma, mb) = (pga_motor(&ia), pga_motor(&ib));
    let x = pga_point(&p);
    let (da, db, dx) = (ma.to_dense(), mb.to_dense(), x.to_dense());
    let (ha, hb) = (
        hand::DualQuat::from_isometry(&ia),
        hand::DualQuat::from_isometry(&ib),
    );
    let frame = hand::Frame::from_isometry(&ia);
    let pa = [p.x, p.y, p.z];
    let expect_m = pga_motor(&(ia * ib)).to_array().to_vec();
    // A motor and its negative are the same motion.
    let signed = |m: pga::Motor| {
        let a = m.to_array();
        let s = if (a[0] > 0.0) == (expect_m[0] > 0.0) {
            1.0
        } else {
            -1.0
        };
        a.map(|x| s * x).to_vec()
    };
    close(&signed(ma * mb), &expect_m, "pga_motor_motor typed");
    close(
        &signed(pga::Motor::from_dense(da * db)),
        &expect_m,
        "pga_motor_motor dense",
    );
    let expect_p: Vec<f64> = (ia * p).coords.iter().copied().collect();
    close(&pga_down(ma >> x), &expect_p, "pga_motor_point typed");
    close(
        &pga_down(pga::Point::from_dense(da.sandwich(&dx))),
        &expect_p,
        "pga_motor_point dense",
    );

    let mut g = c.benchmark_group("pga_motor_motor");
    run(&mut g, "typed", (ma, mb), |(a, b)| a * b);
    run(&mut g, "hand", (ha, hb), |(a, b)| hand::dq_mul(a, b));
    run(&mut g, "dense", (da, db), |(a, b)| a * b);
    #[cfg(feature = "peers")]
    {
        let (ca, cb) = (peers::pga_motor(&ia, |x| x), peers::pga_motor(&ib, |x| x));
        {
            use clifford::ops::Transform;
            let ab = clifford::ops::Versor::compose(&ca, &cb);
            let q: Vec<f64> = (ia * ib * p).coords.iter().copied().collect();
            close(
                &peers::pga_point_values(&ab.transform(&peers::pga_point(&p, |x| x))),
                &q,
                "pga_motor_motor clifford",
            );
        }
        run(&mut g, "clifford", (ca, cb), |(a, b)| {
            clifford::ops::Versor::compose(&a, &b)
        });
    }
    g.finish();

    let mut g = c.benchmark_group("pga_motor_point");
    run(&mut g, "typed", (ma, x), |(m, x)| m >> x);
    run(&mut g, "hand", (frame, pa), |(f, p)| hand::transform(&f, p));
    run(&mut g, "hand_dq", (ha, pa), |(m, p)| {
        hand::dq_transform(&m, p)
    });
    run(&mut g, "dense", (da, dx), |(m, x)| m.sandwich(&x));
    #[cfg(feature = "peers")]
    {
        use clifford::ops::Transform;
        let (cm, cx) = (peers::pga_motor(&ia, |x| x), peers::pga_point(&p, |x| x));
        close(
            &peers::pga_point_values(&cm.transform(&cx)),
            &expect_p,
            "pga_motor_point clifford",
        );
        run(&mut g, "clifford", (cm, cx), |(m, x)| m.transform(&x));
    }
    g.finish();

    // f32, where geometric_algebra (f32 only) joins.
    let m32 = |m: pga::Motor| pga::Motor::<f32>::from_array(arr(m.to_array(), |v| v as f32));
    let (ma32, mb32) = (m32(ma), m32(mb));
    let x32 = pga::Point::<f32>::from_array(arr(x.to_array(), |v| v as f32));
    let (ha32, hb32) = (ha.cast::<f32>(), hb.cast::<f32>());
    let frame32 = frame.cast::<f32>();
    let pa32 = arr(pa, |v| v as f32);
    let mut g = c.benchmark_group("pga_motor_motor_f32");
    run(&mut g, "typed", (ma32, mb32), |(a, b)| a * b);
    run(
        &mut g,
        "dense",
        (ma32.to_dense(), mb32.to_dense()),
        |(a, b)| a * b,
    );
    run(&mut g, "hand", (ha32, hb32), |(a, b)| hand::dq_mul(a, b));
    #[cfg(feature = "peers")]
    {
        use geometric_algebra::GeometricProduct;
        let (ca, cb) = (
            peers::pga_motor(&ia, |x| x as f32),
            peers::pga_motor(&ib, |x| x as f32),
        );
        run(&mut g, "clifford", (ca, cb), |(a, b)| {
            clifford::ops::Versor::compose(&a, &b)
        });
        let (ga_a, ga_b) = (peers::ga_motor(ma), peers::ga_motor(mb));
        close32(
            &peers::ga_motor_values(ga_a.geometric_product(ga_b)),
            &(ma32 * mb32).to_array(),
            "pga_motor_motor_f32 geometric_algebra",
        );
        run(&mut g, "geometric_algebra", (ga_a, ga_b), |(a, b)| {
            a.geometric_product(b)
        });
    }
    g.finish();

    let mut g = c.benchmark_group("pga_motor_point_f32");
    run(&mut g, "typed", (ma32, x32), |(m, x)| m >> x);
    run(
        &mut g,
        "dense",
        (ma32.to_dense(), x32.to_dense()),
        |(m, x)| m.sandwich(&x),
    );
    run(&mut g, "hand", (frame32, pa32), |(f, p)| {
        hand::transform(&f, p)
    });
    run(&mut g, "hand_dq", (ha32, pa32), |(m, p)| {
        hand::dq_transform(&m, p)
    });
    #[cfg(feature = "peers")]
    {
        use clifford::ops::Transform;
        use geometric_algebra::Transformation;
        let (cm, cx) = (
            peers::pga_motor(&ia, |x| x as f32),
            peers::pga_point(&p, |x| x as f32),
        );
        run(&mut g, "clifford", (cm, cx), |(m, x)| m.transform(&x));
        let (gm, gx) = (peers::ga_motor(ma), peers::ga_point(x));
        close32(
            &peers::ga_point_values(gm.transformation(gx)),
            &expect_p.iter().map(|&e| e as f32).collect::<Vec<_>>(),
            "pga_motor_point_f32 geometric_algebra",
        );
        run(&mut g, "geometric_algebra", (gm, gx), |(m, x)| {
            m.transformation(x)
        });
    }
    g.finish();
}

/// `Motor::action()` then `apply_all` on 1000 points, against nalgebra's `Isometry3 * Point3`
/// on the same points (both in place; the motion is applied over and over, which keeps the
/// points bounded: a screw motion only drifts them linearly along its axis).
fn batch_points(c: &mut Criterion) {
    const N: usize = 1000;
    let mut rng = Rng(0x6270);
    let iso = rng.isometry();
    let m = cga::Motor::from_isometry(&iso);
    let pts: Vec<na::Point3<f64>> = (0..N).map(|_| rng.point()).collect();

    let mut a = pts.clone();
    m.action().apply_all(&mut a);
    let b: Vec<na::Point3<f64>> = pts.iter().map(|p| iso * p).collect();
    let flat = |v: &[na::Point3<f64>]| {
        v.iter()
            .flat_map(|p| p.coords.iter().copied())
            .collect::<Vec<_>>()
    };
    close(&flat(&a), &flat(&b), "batch_points typed_action");

    let mut g = c.benchmark_group("batch_points");
    g.throughput(criterion::Throughput::Elements(N as u64));
    let mut buf = pts.clone();
    g.bench_function("typed_action", |bch| {
        bch.iter(|| {
            let action = black_box(m).action();
            action.apply_all(black_box(&mut buf));
        })
    });
    let mut buf = pts.clone();
    g.bench_function("typed_sandwich", |bch| {
        bch.iter(|| {
            let m = black_box(m);
            for p in black_box(&mut buf).iter_mut() {
                *p = cga::down(m >> cga::up(p)).unwrap_or(*p);
            }
        })
    });
    let mut hbuf: Vec<[f64; 3]> = pts.iter().map(|p| [p.x, p.y, p.z]).collect();
    let frame = hand::Frame::from_isometry(&iso);
    g.bench_function("hand", |bch| {
        bch.iter(|| {
            let f = black_box(frame);
            for p in black_box(&mut hbuf).iter_mut() {
                *p = hand::transform(&f, *p);
            }
        })
    });
    let mut buf = pts.clone();
    g.bench_function("nalgebra_iso", |bch| {
        bch.iter(|| {
            let iso = black_box(iso);
            for p in black_box(&mut buf).iter_mut() {
                *p = iso * *p;
            }
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(30);
    targets = motor_motor, motor_point, motor_line, constructions, rotor_rotor, pga_products, batch_points
}

// ---------------------------------------------------------------------------------------------
// Paired A/B ratios
// ---------------------------------------------------------------------------------------------

/// The paired ratios behind the goals, written to `target/criterion/paired.json` for the
/// report. With `only` non-empty, just the groups whose name contains one of its strings,
/// written to `target/criterion/paired-only.json` and, as a Markdown table with the date,
/// machine load and compiler flags, `paired-only.md`.
fn paired_ratios(only: &[String]) {
    let want = |g: &str| only.is_empty() || only.iter().any(|f| g.contains(f.as_str()));
    let mut out: Vec<(String, String, String, [f64; 5])> = Vec::new();
    let mut push = |group: &str, a: &str, b: &str, v: [f64; 5]| {
        eprintln!(
            "paired {group}: {a} {:.2} ns, {b} {:.2} ns, {a}/{b} = {:.3} (IQR {:.3}–{:.3})",
            v[0], v[1], v[2], v[3], v[4]
        );
        out.push((group.into(), a.into(), b.into(), v));
    };
    let load_before = load_average();
    let mut rng = Rng(0x6d6d);
    let (ia, ib) = (rng.isometry(), rng.isometry());
    let (ma, mb) = (
        cga::Motor::from_isometry(&ia),
        cga::Motor::from_isometry(&ib),
    );
    let (ha, hb) = (
        hand::DualQuat::from_isometry(&ia),
        hand::DualQuat::from_isometry(&ib),
    );
    let (ha32, hb32) = (ha.cast::<f32>(), hb.cast::<f32>());
    let (it, rounds) = (2000, 401);
    let typed_mm = || {
        black_box(black_box(ma) * black_box(mb));
    };
    if want("motor_motor") {
        push(
            "motor_motor",
            "typed",
            "hand",
            paired(it, rounds, typed_mm, || {
                black_box(hand::dq_mul(black_box(ha), black_box(hb)));
            }),
        );
    }
    #[cfg(feature = "peers")]
    if want("motor_motor") {
        let (ca, cb) = (peers::motor(ma, |x| x), peers::motor(mb, |x| x));
        push(
            "motor_motor",
            "typed",
            "clifford",
            paired(it, rounds, typed_mm, || {
                black_box(black_box(ca) * black_box(cb));
            }),
        );
    }
    if want("motor_motor_f32") {
        let to32 =
            |m: cga::Motor| cga::algebra::Motor::<f32>::from_array(arr(m.to_array(), |x| x as f32));
        let (ma32, mb32) = (to32(ma), to32(mb));
        close32(
            &(ma32 * mb32).to_array(),
            &to32(ma * mb).to_array(),
            "motor_motor_f32 typed",
        );
        push(
            "motor_motor_f32",
            "typed",
            "hand",
            paired(
                it,
                rounds,
                || {
                    black_box(black_box(ma32) * black_box(mb32));
                },
                || {
                    black_box(hand::dq_mul(black_box(ha32), black_box(hb32)));
                },
            ),
        );
    }
    let x = cga::up(&rng.point());
    let p = cga::down(x).unwrap();
    let frame = hand::Frame::from_isometry(&ia);
    if want("motor_point") {
        push(
            "motor_point",
            "typed",
            "hand",
            paired(
                it,
                rounds,
                || {
                    black_box(black_box(ma) >> black_box(x));
                },
                || {
                    black_box(hand::transform(
                        &black_box(frame),
                        black_box([p.x, p.y, p.z]),
                    ));
                },
            ),
        );
    }
    let (pa, pb) = (pga_motor(&ia), pga_motor(&ib));
    if want("pga_motor_motor") {
        push(
            "pga_motor_motor",
            "typed",
            "hand",
            paired(
                it,
                rounds,
                || {
                    black_box(black_box(pa) * black_box(pb));
                },
                || {
                    black_box(hand::dq_mul(black_box(ha), black_box(hb)));
                },
            ),
        );
    }
    if want("pga_motor_motor_f32") {
        let m32 = |m: pga::Motor| pga::Motor::<f32>::from_array(arr(m.to_array(), |v| v as f32));
        let (pa32, pb32) = (m32(pa), m32(pb));
        close32(
            &(pa32 * pb32).to_array(),
            &m32(pa * pb).to_array(),
            "pga_motor_motor_f32 typed",
        );
        push(
            "pga_motor_motor_f32",
            "typed",
            "hand",
            paired(
                it,
                rounds,
                || {
                    black_box(black_box(pa32) * black_box(pb32));
                },
                || {
                    black_box(hand::dq_mul(black_box(ha32), black_box(hb32)));
                },
            ),
        );
    }
    let (qa, qb) = (ia.rotation, ib.rotation);
    let (ra, rb) = (g3_rotor(&qa), g3_rotor(&qb));
    if want("rotor_rotor") {
        let (ha, hb) = (quat(&qa), quat(&qb));
        push(
            "rotor_rotor",
            "typed",
            "hand",
            paired(
                it,
                rounds,
                || {
                    black_box(black_box(ra) * black_box(rb));
                },
                || {
                    black_box(hand::qmul(black_box(ha), black_box(hb)));
                },
            ),
        );
    }
    if want("rotor_rotor_f32") {
        let r32 = |r: g3::Rotor| g3::Rotor::<f32>::from_array(arr(r.to_array(), |v| v as f32));
        let (ra32, rb32) = (r32(ra), r32(rb));
        let q32 = |q: &na::UnitQuaternion<f64>| {
            let h = quat(q);
            hand::Quat {
                w: h.w as f32,
                x: h.x as f32,
                y: h.y as f32,
                z: h.z as f32,
            }
        };
        let (qa32, qb32) = (q32(&qa), q32(&qb));
        let h = hand::qmul(qa32, qb32);
        // i ↔ −e23, j ↔ −e31, k ↔ −e12.
        close32(
            &(ra32 * rb32).to_array(),
            &[h.w, -h.x, -h.y, -h.z],
            "rotor_rotor_f32 typed",
        );
        push(
            "rotor_rotor_f32",
            "typed",
            "hand",
            paired(
                it,
                rounds,
                || {
                    black_box(black_box(ra32) * black_box(rb32));
                },
                || {
                    black_box(hand::qmul(black_box(qa32), black_box(qb32)));
                },
            ),
        );
    }
    // The same six products in a batch and in a chain (`products/regimes.rs`), on
    // `LEN` random motions, each variant checked against nalgebra's composition first.
    let (isos_a, isos_b): (Vec<_>, Vec<_>) = (0..regimes::LEN)
        .map(|_| (rng.isometry(), rng.isometry()))
        .unzip();
    let chained: Vec<na::Isometry3<f64>> = isos_b
        .iter()
        .scan(isos_a[0], |x, b| {
            *x *= b;
            Some(*x)
        })
        .collect();
    let iso = |k: usize, chain: bool| {
        if chain {
            chained[k]
        } else {
            isos_a[k] * isos_b[k]
        }
    };
    let per_product = |mut v: [f64; 5]| {
        v[0] /= regimes::LEN as f64;
        v[1] /= regimes::LEN as f64;
        v
    };
    // `regimes!(group, typed inputs, typed value, typed expectation, hand inputs, hand
    // value, hand expectation, tolerance)`: checks both, then pushes `group/batch` and
    // `group/chain`.
    macro_rules! regimes {
        ($g:expr, ($ta:expr, $tb:expr, $tf:expr), $tv:expr, $te:expr, ($ha:expr, $hb:expr, $hf:expr), $hv:expr, $he:expr, $tol:expr) => {
            if want($g) {
                let (ta, tb, ha, hb) = ($ta, $tb, $ha, $hb);
                regimes::check(
                    (&ta, &tb, $tf),
                    $tv,
                    |k, c| $te(&iso(k, c)),
                    $tol,
                    concat!($g, " typed"),
                );
                regimes::check(
                    (&ha, &hb, $hf),
                    $hv,
                    |k, c| $he(&iso(k, c)),
                    $tol,
                    concat!($g, " hand"),
                );
                let (mut to, mut ho) = (ta.clone(), ha.clone());
                let v = paired(
                    20,
                    rounds,
                    || regimes::batch(&ta, &tb, &mut to, $tf),
                    || regimes::batch(&ha, &hb, &mut ho, $hf),
                );
                push(concat!($g, "/batch"), "typed", "hand", per_product(v));
                let v = paired(
                    20,
                    rounds,
                    || {
                        regimes::chain(ta[0], &tb, $tf);
                    },
                    || {
                        regimes::chain(ha[0], &hb, $hf);
                    },
                );
                push(concat!($g, "/chain"), "typed", "hand", per_product(v));
            }
        };
    }
    let both = |f: &dyn Fn(&na::Isometry3<f64>) -> cga::Motor| -> (Vec<_>, Vec<_>) {
        (
            isos_a.iter().map(f).collect(),
            isos_b.iter().map(f).collect(),
        )
    };
    let (ca, cb) = both(&cga::Motor::from_isometry);
    let (pa_, pb_) = (
        isos_a.iter().map(pga_motor).collect::<Vec<_>>(),
        isos_b.iter().map(pga_motor).collect::<Vec<_>>(),
    );
    let (da, db) = (
        isos_a
            .iter()
            .map(hand::DualQuat::from_isometry)
            .collect::<Vec<_>>(),
        isos_b
            .iter()
            .map(hand::DualQuat::from_isometry)
            .collect::<Vec<_>>(),
    );
    let rot = |i: &na::Isometry3<f64>| g3_rotor(&i.rotation);
    let hq = |i: &na::Isometry3<f64>| quat(&i.rotation);
    let (ga_, gb_) = (
        isos_a.iter().map(rot).collect::<Vec<_>>(),
        isos_b.iter().map(rot).collect::<Vec<_>>(),
    );
    let (qa_, qb_) = (
        isos_a.iter().map(hq).collect::<Vec<_>>(),
        isos_b.iter().map(hq).collect::<Vec<_>>(),
    );
    let c32 =
        |m: &cga::Motor| cga::algebra::Motor::<f32>::from_array(arr(m.to_array(), |x| x as f32));
    let p32 = |m: &pga::Motor| pga::Motor::<f32>::from_array(arr(m.to_array(), |x| x as f32));
    let g32 = |r: &g3::Rotor| g3::Rotor::<f32>::from_array(arr(r.to_array(), |x| x as f32));
    let d32 = |d: &hand::DualQuat<f64>| d.cast::<f32>();
    let q32 = |q: &hand::Quat<f64>| hand::Quat {
        w: q.w as f32,
        x: q.x as f32,
        y: q.y as f32,
        z: q.z as f32,
    };
    let v32 = |v: Vec<f32>| v.into_iter().map(f64::from).collect::<Vec<f64>>();
    let dq_value = |d: &hand::DualQuat<f64>| d.values();
    let q_value = |q: &hand::Quat<f64>| vec![q.w, q.x, q.y, q.z];
    let map = |v: &[cga::Motor]| v.iter().map(c32).collect::<Vec<_>>();
    let (da32, db32): (Vec<_>, Vec<_>) =
        (da.iter().map(d32).collect(), db.iter().map(d32).collect());
    regimes!(
        "motor_motor",
        (ca.clone(), cb.clone(), |x, y| x * y),
        |m: &cga::Motor| cga_values(*m),
        iso_values,
        (da.clone(), db.clone(), hand::dq_mul),
        dq_value,
        iso_values,
        1e-9
    );
    regimes!(
        "motor_motor_f32",
        (map(&ca), map(&cb), |x, y| x * y),
        |m: &cga::algebra::Motor<f32>| cga_values(cga::Motor::from_array(arr(
            m.to_array(),
            f64::from
        ))),
        iso_values,
        (da32.clone(), db32.clone(), hand::dq_mul),
        |d: &hand::DualQuat<f32>| d.cast::<f64>().values(),
        iso_values,
        2e-3
    );
    regimes!(
        "pga_motor_motor",
        (pa_.clone(), pb_.clone(), |x, y| x * y),
        |m: &pga::Motor| m.to_array().to_vec(),
        |i: &na::Isometry3<f64>| pga_motor(i).to_array().to_vec(),
        (da.clone(), db.clone(), hand::dq_mul),
        dq_value,
        iso_values,
        1e-9
    );
    regimes!(
        "pga_motor_motor_f32",
        (
            pa_.iter().map(p32).collect::<Vec<_>>(),
            pb_.iter().map(p32).collect::<Vec<_>>(),
            |x, y| x * y
        ),
        |m: &pga::Motor<f32>| v32(m.to_array().to_vec()),
        |i: &na::Isometry3<f64>| pga_motor(i).to_array().to_vec(),
        (da32.clone(), db32.clone(), hand::dq_mul),
        |d: &hand::DualQuat<f32>| d.cast::<f64>().values(),
        iso_values,
        2e-3
    );
    regimes!(
        "rotor_rotor",
        (ga_.clone(), gb_.clone(), |x, y| x * y),
        |r: &g3::Rotor| r.to_array().to_vec(),
        |i: &na::Isometry3<f64>| rot(i).to_array().to_vec(),
        (qa_.clone(), qb_.clone(), hand::qmul),
        q_value,
        |i: &na::Isometry3<f64>| q_value(&hq(i)),
        1e-9
    );
    regimes!(
        "rotor_rotor_f32",
        (
            ga_.iter().map(g32).collect::<Vec<_>>(),
            gb_.iter().map(g32).collect::<Vec<_>>(),
            |x, y| x * y
        ),
        |r: &g3::Rotor<f32>| v32(r.to_array().to_vec()),
        |i: &na::Isometry3<f64>| rot(i).to_array().to_vec(),
        (
            qa_.iter().map(q32).collect::<Vec<_>>(),
            qb_.iter().map(q32).collect::<Vec<_>>(),
            hand::qmul
        ),
        |q: &hand::Quat<f32>| vec![
            f64::from(q.w),
            f64::from(q.x),
            f64::from(q.y),
            f64::from(q.z)
        ],
        |i: &na::Isometry3<f64>| q_value(&hq(i)),
        2e-3
    );
    if want("batch_points") {
        let pts: Vec<na::Point3<f64>> = (0..1000).map(|_| rng.point()).collect();
        let (mut b1, mut b2) = (pts.clone(), pts);
        push(
            "batch_points",
            "typed_action",
            "nalgebra_iso",
            paired(
                20,
                rounds,
                || black_box(ma).action().apply_all(black_box(&mut b1)),
                || {
                    let iso = black_box(ia);
                    for q in black_box(&mut b2).iter_mut() {
                        *q = iso * *q;
                    }
                },
            ),
        );
    }
    let load_after = load_average();

    let json: Vec<String> = out
        .iter()
        .map(|(g, a, b, v)| {
            format!(
                "{{\"group\":\"{g}\",\"a\":\"{a}\",\"b\":\"{b}\",\"a_ns\":{},\"b_ns\":{},\"ratio\":{},\"ratio_q1\":{},\"ratio_q3\":{}}}",
                v[0], v[1], v[2], v[3], v[4]
            )
        })
        .collect();
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"))
        .join("criterion");
    let _ = std::fs::create_dir_all(&dir);
    let name = if only.is_empty() {
        "paired"
    } else {
        "paired-only"
    };
    std::fs::write(
        dir.join(format!("{name}.json")),
        format!("[{}]\n", json.join(",\n")),
    )
    .expect("writing target/criterion/paired*.json");
    if !only.is_empty() {
        let mut md = String::new();
        md.push_str(
            "| group | A | B | A ns/call | B ns/call | A/B median | IQR |\n| --- | --- | --- | ---: | ---: | ---: | --- |\n",
        );
        for (g, a, b, v) in &out {
            md.push_str(&format!(
                "| {g} | {a} | {b} | {:.2} | {:.2} | {:.3} | {:.3}–{:.3} |\n",
                v[0], v[1], v[2], v[3], v[4]
            ));
        }
        md.push_str(&format!(
            "\n{rounds} rounds of {it}-call blocks (`/batch` and `/chain` groups: 20-call \
             blocks of {} products, times per product), A and B alternating (order swapped \
             every round); medians of the per-round times and ratios. Machine: {}. Load average \
             (1, 5, 15 min) before: {load_before}; after: {load_after}. Compiler: {}, profile \
             `bench` (opt-level 3, debug = false), RUSTFLAGS = `{}`, target {}.\n",
            regimes::LEN,
            machine(),
            rustc_version(),
            std::env::var("RUSTFLAGS").unwrap_or_default(),
            std::env::consts::ARCH,
        ));
        std::fs::write(dir.join(format!("{name}.md")), md)
            .expect("writing target/criterion/paired-only.md");
    }
}

/// `rustc -V` of the toolchain on the path (the one `cargo bench` built with).
fn rustc_version() -> String {
    std::process::Command::new("rustc")
        .arg("-V")
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map_or_else(|| "unknown".into(), |s| s.trim().to_string())
}

/// The CPU model (`/proc/cpuinfo`) and the number of CPUs available.
fn machine() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let n = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{model}, {n} CPUs")
}

/// `/proc/loadavg`'s first three fields, or `unknown`.
fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|| "unknown".into())
}

fn main() {
    // `paired` (or `paired:GROUP,GROUP…`, substrings of the group names) runs only the
    // paired ratios; a full run (no filter) runs everything. Neither under `--test` or
    // `--list`.
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quick = args.iter().any(|a| a == "--test" || a == "--list");
    let filters: Vec<&String> = args.iter().filter(|a| !a.starts_with("--")).collect();
    let paired_only: Option<Vec<String>> = filters.iter().find_map(|f| {
        f.strip_prefix("paired").map(|rest| {
            rest.trim_start_matches(':')
                .split(',')
                .filter(|g| !g.is_empty())
                .map(String::from)
                .collect()
        })
    });
    if let Some(only) = paired_only {
        if !quick {
            paired_ratios(&only);
        }
        return;
    }
    benches();
    if !quick && filters.is_empty() {
        paired_ratios(&[]);
    }
    Criterion::default().configure_from_args().final_summary();
}
