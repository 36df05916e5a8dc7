//! `#[simd]` types against the scalar typed code and a klein-style reference.
//!
//! Variants, each group on the same 256 random rigid motions (and points):
//!
//! - `simd`: a `#[simd]` type of `ga::algebra!` (the motor in lanes, its products as
//!   lane-wise kernels);
//! - `typed`: the same declaration without `#[simd]` (today's scalar typed code);
//! - `klein`: a reference written here from the formulas klein (C++, Jeremy Ong)
//!   publishes for PGA, in its layout: a motor as two registers `(1, e23, e31, e12)` and
//!   `(e0123, e01, e02, e03)`, motor∘motor as its 12-multiply `gpMM`, motor on a point
//!   as its `sw312`. `f32` with SSE; `f64` with AVX2 only (`__m256d`; the group shows
//!   no `klein` row otherwise). The conformal motor uses the same code: the
//!   subalgebra of `e1, e2, e3, ei` is G(3,0,1) with `ei` for `e0`
//!   (`e01 = −e1i`, `e0123 = −e123i`, `e31 = −e13`).
//!
//! Three regimes, paired (A and B alternating, order swapped every round, as
//! `products.rs` does): `single` (one call on `black_box`ed values), `batch`
//! (`out[k] = a[k] ∘ b[k]` over 256), `chain` (`x = x ∘ b[k]`, or `x = m[k] >> x`:
//! each waits for the last). Every variant is checked against the others first.
//!
//! `cargo bench -p ga-benches --bench simd` writes `target/criterion/simd.md`
//! (the table of `benches/results/macro_simd.md`); `-- --test` runs the checks only.

use criterion::black_box;
use nalgebra as na;

#[path = "products/regimes.rs"]
#[allow(dead_code)]
mod regimes;

use regimes::{paired, LEN};

macro_rules! pga_decl {
    ($name:ident $(, #[$simd:ident])?) => {
        ga::algebra! {
            /// Projective 3D, `e0` first, the motor in klein's blade order.
            pub mod $name {
                basis = [e0 = 0, e1 = 1, e2 = 1, e3 = 1];
                types {
                    Scalar = [1];
                    $(#[$simd])? Point = [e123, e032, e013, e021];
                    $(#[$simd])? #[versor] Motor = [1, e23, e31, e12, e01, e02, e03, e0123];
                }
            }
        }
    };
}

macro_rules! cga_decl {
    ($name:ident $(, #[$simd:ident])?) => {
        ga::algebra! {
            /// Conformal GA in the null basis, as `cga-robotics` declares it.
            pub mod $name {
                orthonormal = [e1 = 1, e2 = 1, e3 = 1, e4 = 1, e5 = -1];
                basis = [eo = (e5 - e4) / 2, e1, e2, e3, ei = e4 + e5];
                types {
                    Scalar = [1];
                    $(#[$simd])? Point = [eo, e1, e2, e3, ei];
                    $(#[$simd])? #[versor] Motor = [1, e12, e13, e23, e1i, e2i, e3i, e123i];
                }
            }
        }
    };
}

pga_decl!(pga_s, #[simd]);
pga_decl!(pga);
cga_decl!(cga_s, #[simd]);
cga_decl!(cga);

/// The klein-style reference: `gpMM` and `sw312` for one register type.
macro_rules! klein_impl {
    ($module:ident, $e:ty, $reg:ty, $mul:ident, $add:ident, $sub:ident, $xor:ident, $set:ident, $swz:ident) => {
        pub mod $module {
            #[allow(unused_imports)]
            use super::*;
            use core::arch::x86_64::*;

            /// A motor: `(1, e23, e31, e12)` and `(e0123, e01, e02, e03)`.
            #[derive(Clone, Copy, Debug)]
            #[repr(C, align(16))]
            pub struct Motor {
                pub p1: $reg,
                pub p2: $reg,
            }

            /// A point `(e123, e032, e013, e021)`.
            #[derive(Clone, Copy, Debug)]
            #[repr(C, align(16))]
            pub struct Point(pub $reg);

            /// Lanes `(i, j, k, l)` of `v`, lane 0 first.
            macro_rules! sw {
                ($v:expr, $i:literal, $j:literal, $k:literal, $l:literal) => {
                    $swz::<{ $i | ($j << 2) | ($k << 4) | ($l << 6) }>($v, $v)
                };
            }

            #[inline(always)]
            fn flip0(v: $reg) -> $reg {
                unsafe { $xor(v, $set(0.0, 0.0, 0.0, -0.0)) }
            }

            #[inline(always)]
            fn mul(a: $reg, b: $reg) -> $reg {
                unsafe { $mul(a, b) }
            }

            #[inline(always)]
            fn add(a: $reg, b: $reg) -> $reg {
                unsafe { $add(a, b) }
            }

            #[inline(always)]
            fn sub(a: $reg, b: $reg) -> $reg {
                unsafe { $sub(a, b) }
            }

            impl Motor {
                /// From the eight coefficients, klein's order.
                pub fn new(c: [$e; 8]) -> Motor {
                    unsafe {
                        Motor {
                            p1: $set(c[3], c[2], c[1], c[0]),
                            p2: $set(c[7], c[6], c[5], c[4]),
                        }
                    }
                }

                /// The coefficients, klein's order.
                pub fn values(&self) -> [$e; 8] {
                    let (a, b): ([$e; 4], [$e; 4]) = unsafe {
                        (
                            core::mem::transmute::<$reg, [$e; 4]>(self.p1),
                            core::mem::transmute::<$reg, [$e; 4]>(self.p2),
                        )
                    };
                    [a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]]
                }
            }

            impl Point {
                /// From `(e123, e032, e013, e021)`.
                pub fn new(c: [$e; 4]) -> Point {
                    unsafe { Point($set(c[3], c[2], c[1], c[0])) }
                }

                /// `(e123, e032, e013, e021)`.
                pub fn values(&self) -> [$e; 4] {
                    unsafe { core::mem::transmute::<$reg, [$e; 4]>(self.0) }
                }
            }

            /// Motor composition, klein's `gpMM` (12 multiplies).
            #[inline]
            pub fn mul_mm(m: Motor, n: Motor) -> Motor {
                unsafe {
                    let (a, b, c, d) = (m.p1, m.p2, n.p1, n.p2);
                    let a_xxxx = sw!(a, 0, 0, 0, 0);
                    let a_zyzw = sw!(a, 2, 1, 2, 3);
                    let a_ywyz = sw!(a, 1, 3, 1, 2);
                    let a_wzwy = sw!(a, 3, 2, 3, 1);
                    let c_wwyz = sw!(c, 3, 3, 1, 2);
                    let c_yzwy = sw!(c, 1, 2, 3, 1);
                    let mut e = mul(a_xxxx, c);
                    let t = add(mul(a_ywyz, c_yzwy), mul(a_zyzw, sw!(c, 2, 0, 0, 0)));
                    e = add(e, flip0(t));
                    e = sub(e, mul(a_wzwy, c_wwyz));
                    let mut f = mul(a_xxxx, d);
                    f = add(f, mul(b, sw!(c, 0, 0, 0, 0)));
                    f = add(f, mul(a_ywyz, sw!(d, 1, 2, 3, 1)));
                    f = add(f, mul(sw!(b, 1, 3, 1, 2), c_yzwy));
                    let mut t = mul(a_zyzw, sw!(d, 2, 0, 0, 0));
                    t = add(t, mul(a_wzwy, sw!(d, 3, 3, 1, 2)));
                    t = add(t, mul(sw!(b, 2, 0, 0, 0), sw!(c, 2, 1, 2, 3)));
                    t = add(t, mul(sw!(b, 3, 2, 3, 1), c_wwyz));
                    f = sub(f, flip0(t));
                    Motor { p1: e, p2: f }
                }
            }

            /// A motor on a point, klein's `sw312`.
            #[inline]
            pub fn apply(m: Motor, p: Point) -> Point {
                unsafe {
                    let (b, c, a) = (m.p1, m.p2, p.0);
                    let two = $set(2.0, 2.0, 2.0, 0.0);
                    let b0 = sw!(b, 0, 0, 0, 0);
                    let b_xwyz = sw!(b, 0, 3, 1, 2);
                    let b_xzwy = sw!(b, 0, 2, 3, 1);
                    let t1 = mul(sub(mul(b, b_xwyz), mul(b0, b_xzwy)), two);
                    let t2 = mul(add(mul(b0, b_xwyz), mul(b_xzwy, b)), two);
                    let s = sw!(b, 1, 0, 0, 0);
                    let mut t3 = add(mul(b, b), mul(s, s));
                    let (u, v) = (sw!(b, 2, 3, 1, 2), sw!(b, 3, 2, 3, 1));
                    t3 = sub(t3, flip0(add(mul(u, u), mul(v, v))));
                    let mut t4 = mul(b_xzwy, sw!(c, 0, 3, 1, 2));
                    t4 = sub(t4, mul(b0, c));
                    t4 = sub(t4, mul(b_xwyz, sw!(c, 0, 2, 3, 1)));
                    t4 = sub(t4, mul(b, sw!(c, 0, 0, 0, 0)));
                    t4 = mul(t4, two);
                    let mut o = mul(t1, sw!(a, 0, 3, 1, 2));
                    o = add(o, mul(t2, sw!(a, 0, 2, 3, 1)));
                    o = add(o, mul(t3, a));
                    o = add(o, mul(t4, sw!(a, 0, 0, 0, 0)));
                    Point(o)
                }
            }
        }
    };
}

/// `_mm_shuffle_ps(a, b, M)` with `M` a const parameter, for the macro above.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn shuffle_ps<const M: i32>(
    a: core::arch::x86_64::__m128,
    b: core::arch::x86_64::__m128,
) -> core::arch::x86_64::__m128 {
    core::arch::x86_64::_mm_shuffle_ps::<M>(a, b)
}

/// `_mm256_permute4x64_pd(a, M)` (the second operand is `a` again).
#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
#[inline(always)]
unsafe fn permute_pd<const M: i32>(
    a: core::arch::x86_64::__m256d,
    _b: core::arch::x86_64::__m256d,
) -> core::arch::x86_64::__m256d {
    core::arch::x86_64::_mm256_permute4x64_pd::<M>(a)
}

#[cfg(target_arch = "x86_64")]
klein_impl!(
    klein32, f32, __m128, _mm_mul_ps, _mm_add_ps, _mm_sub_ps, _mm_xor_ps, _mm_set_ps, shuffle_ps
);
#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
klein_impl!(
    klein64,
    f64,
    __m256d,
    _mm256_mul_pd,
    _mm256_add_pd,
    _mm256_sub_pd,
    _mm256_xor_pd,
    _mm256_set_pd,
    permute_pd
);
// ---------------------------------------------------------------------------------------------
// Inputs
// ---------------------------------------------------------------------------------------------

/// SplitMix64: random but fixed inputs.
struct Rng(u64);

impl Rng {
    fn f(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn vec3(&mut self) -> na::Vector3<f64> {
        na::Vector3::new(self.f(), self.f(), self.f())
    }
    fn isometry(&mut self) -> na::Isometry3<f64> {
        let axis = na::Unit::new_normalize(self.vec3() + na::Vector3::new(0.1, 0.0, 0.0));
        na::Isometry3::from_parts(
            na::Translation3::from(self.vec3()),
            na::UnitQuaternion::from_axis_angle(&axis, std::f64::consts::PI * self.f()),
        )
    }
}

/// The PGA motor of an isometry, `[1, e23, e31, e12, e01, e02, e03, e0123]`: `T R`
/// with `R = cos(θ/2) − sin(θ/2) n·(e23, e31, e12)`, `T = 1 − ½ t·(e01, e02, e03)`.
fn pga_motor(iso: &na::Isometry3<f64>) -> [f64; 8] {
    let (axis, angle) = iso
        .rotation
        .axis_angle()
        .unwrap_or((na::Vector3::x_axis(), 0.0));
    let (s, c) = (0.5 * angle).sin_cos();
    let r = pga::Motor::new(c, -s * axis.x, -s * axis.y, -s * axis.z, 0.0, 0.0, 0.0, 0.0);
    let t = iso.translation.vector;
    let tr = pga::Motor::new(1.0, 0.0, 0.0, 0.0, -0.5 * t.x, -0.5 * t.y, -0.5 * t.z, 0.0);
    (tr * r).to_array()
}

/// The same motion as a conformal motor `[1, e12, e13, e23, e1i, e2i, e3i, e123i]`,
/// through `e0 → ei`: `e23, e31, e12 → e23, −e13, e12`; `e0k → −eki`; `e0123 → −e123i`.
fn cga_motor(p: [f64; 8]) -> [f64; 8] {
    [p[0], p[3], -p[2], p[1], -p[4], -p[5], -p[6], -p[7]]
}

/// klein's order `(1, e23, e31, e12, e0123, e01, e02, e03)` of a PGA motor.
fn klein_order(p: [f64; 8]) -> [f64; 8] {
    [p[0], p[1], p[2], p[3], p[7], p[4], p[5], p[6]]
}

/// A conformal motor in klein's order (the inverse map of [`cga_motor`]).
fn cga_to_klein(c: [f64; 8]) -> [f64; 8] {
    klein_order([c[0], c[3], -c[2], c[1], -c[4], -c[5], -c[6], -c[7]])
}

// ---------------------------------------------------------------------------------------------
// Regimes
// ---------------------------------------------------------------------------------------------

/// One variant of a group: the inputs, the operation, one chain step and the values of
/// a result in the group's common coordinates.
struct Variant<A, B, O, F, C, V> {
    name: &'static str,
    a: Vec<A>,
    b: Vec<B>,
    f: F,
    chain: C,
    x0: O,
    value: V,
}

impl<
        A: Copy,
        B: Copy,
        O: Copy,
        F: Fn(A, B) -> O + Copy,
        C: Fn(O, A, B) -> O + Copy,
        V: Fn(&O) -> Vec<f64>,
    > Variant<A, B, O, F, C, V>
{
    #[inline(always)]
    fn single(&self) {
        black_box((self.f)(black_box(self.a[0]), black_box(self.b[0])));
    }

    #[inline(always)]
    fn batch(&self, out: &mut [O]) {
        let (a, b) = (black_box(&self.a), black_box(&self.b));
        for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
            *o = (self.f)(*x, *y);
        }
        black_box(out);
    }

    #[inline(always)]
    fn run_chain(&self) -> O {
        let mut x = black_box(self.x0);
        for (a, b) in black_box(&self.a).iter().zip(black_box(&self.b)) {
            x = (self.chain)(x, *a, *b);
        }
        black_box(x)
    }

    /// The batch outputs and every prefix of the chain, as values.
    fn outputs(&self) -> Vec<Vec<f64>> {
        let mut out: Vec<Vec<f64>> = self
            .a
            .iter()
            .zip(&self.b)
            .map(|(x, y)| (self.value)(&(self.f)(*x, *y)))
            .collect();
        let mut x = self.x0;
        for (a, b) in self.a.iter().zip(&self.b) {
            x = (self.chain)(x, *a, *b);
            out.push((self.value)(&x));
        }
        out
    }
}

/// One line of the report: group, regime, A, B and `paired`'s five numbers.
type Row = (String, &'static str, &'static str, &'static str, [f64; 5]);

/// Checks that `x` and `y` compute the same values (to `tol` times the largest
/// magnitude), then times them in the three regimes, paired.
#[allow(clippy::too_many_arguments)]
fn compare<A1, B1, O1, F1, C1, V1, A2, B2, O2, F2, C2, V2>(
    rows: &mut Vec<Row>,
    group: &str,
    x: &Variant<A1, B1, O1, F1, C1, V1>,
    y: &Variant<A2, B2, O2, F2, C2, V2>,
    tol: f64,
    time: bool,
) where
    A1: Copy,
    B1: Copy,
    O1: Copy,
    F1: Fn(A1, B1) -> O1 + Copy,
    C1: Fn(O1, A1, B1) -> O1 + Copy,
    V1: Fn(&O1) -> Vec<f64>,
    A2: Copy,
    B2: Copy,
    O2: Copy,
    F2: Fn(A2, B2) -> O2 + Copy,
    C2: Fn(O2, A2, B2) -> O2 + Copy,
    V2: Fn(&O2) -> Vec<f64>,
{
    for (k, (u, v)) in x.outputs().iter().zip(y.outputs()).enumerate() {
        let scale = v.iter().fold(1.0f64, |m, c| m.max(c.abs()));
        let err = u
            .iter()
            .zip(&v)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(
            err <= tol * scale,
            "{group}: {} and {} differ by {err:e} at output {k}\n  {u:?}\n  {v:?}",
            x.name,
            y.name
        );
    }
    if !time {
        return;
    }
    let rounds = 401;
    let mut push = |regime: &'static str, r: [f64; 5]| {
        eprintln!(
            "{group}/{regime}: {} {:.2} ns, {} {:.2} ns, ratio {:.3} (IQR {:.3}–{:.3})",
            x.name, r[0], y.name, r[1], r[2], r[3], r[4]
        );
        rows.push((group.to_string(), regime, x.name, y.name, r));
    };
    push("single", paired(2000, rounds, || x.single(), || y.single()));
    let (mut ox, mut oy) = (vec![x.x0; LEN], vec![y.x0; LEN]);
    let per = |mut r: [f64; 5]| {
        r[0] /= LEN as f64;
        r[1] /= LEN as f64;
        r
    };
    push(
        "batch",
        per(paired(20, rounds, || x.batch(&mut ox), || y.batch(&mut oy))),
    );
    push(
        "chain",
        per(paired(
            20,
            rounds,
            || {
                x.run_chain();
            },
            || {
                y.run_chain();
            },
        )),
    );
}

fn f32s<const N: usize>(a: [f64; N]) -> [f32; N] {
    a.map(|v| v as f32)
}

fn wide<const N: usize>(a: [f32; N]) -> Vec<f64> {
    a.iter().map(|&v| f64::from(v)).collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let time = !args.iter().any(|a| a == "--test" || a == "--list");
    let mut rng = Rng(0x51ad);
    let isos: Vec<na::Isometry3<f64>> = (0..2 * LEN).map(|_| rng.isometry()).collect();
    let ma: Vec<[f64; 8]> = isos[..LEN].iter().map(pga_motor).collect();
    let mb: Vec<[f64; 8]> = isos[LEN..].iter().map(pga_motor).collect();
    let pts: Vec<[f64; 4]> = (0..LEN).map(|_| [1.0, rng.f(), rng.f(), rng.f()]).collect();
    let mut rows: Vec<Row> = Vec::new();

    // PGA motor ∘ motor, f32.
    {
        let simd = Variant {
            name: "simd",
            a: ma
                .iter()
                .map(|&m| pga_s::Motor::from_array(f32s(m)))
                .collect(),
            b: mb
                .iter()
                .map(|&m| pga_s::Motor::from_array(f32s(m)))
                .collect(),
            f: |a, b| a * b,
            chain: |x: pga_s::Motor<f32>, _, b| x * b,
            x0: pga_s::Motor::<f32>::ONE,
            value: |m: &pga_s::Motor<f32>| wide(m.to_array()),
        };
        let typed = Variant {
            name: "typed",
            a: ma
                .iter()
                .map(|&m| pga::Motor::from_array(f32s(m)))
                .collect(),
            b: mb
                .iter()
                .map(|&m| pga::Motor::from_array(f32s(m)))
                .collect(),
            f: |a, b| a * b,
            chain: |x: pga::Motor<f32>, _, b| x * b,
            x0: pga::Motor::<f32>::ONE,
            value: |m: &pga::Motor<f32>| wide(m.to_array()),
        };
        #[cfg(target_arch = "x86_64")]
        {
            let k = |m: &[f64; 8]| klein32::Motor::new(f32s(klein_order(*m)));
            let klein = Variant {
                name: "klein",
                a: ma.iter().map(k).collect(),
                b: mb.iter().map(k).collect(),
                f: klein32::mul_mm,
                chain: |x, _, b| klein32::mul_mm(x, b),
                x0: klein32::Motor::new([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
                value: |m: &klein32::Motor| {
                    let v = m.values();
                    wide([v[0], v[1], v[2], v[3], v[5], v[6], v[7], v[4]])
                },
            };
            compare(&mut rows, "pga_motor_motor_f32", &simd, &klein, 2e-4, time);
        }
        compare(&mut rows, "pga_motor_motor_f32", &typed, &simd, 2e-4, time);
    }

    // PGA motor ∘ motor, f64.
    {
        let simd = Variant {
            name: "simd",
            a: ma.iter().map(|&m| pga_s::Motor::from_array(m)).collect(),
            b: mb.iter().map(|&m| pga_s::Motor::from_array(m)).collect(),
            f: |a, b| a * b,
            chain: |x: pga_s::Motor, _, b| x * b,
            x0: <pga_s::Motor>::ONE,
            value: |m: &pga_s::Motor| m.to_array().to_vec(),
        };
        let typed = Variant {
            name: "typed",
            a: ma.iter().map(|&m| pga::Motor::from_array(m)).collect(),
            b: mb.iter().map(|&m| pga::Motor::from_array(m)).collect(),
            f: |a, b| a * b,
            chain: |x: pga::Motor, _, b| x * b,
            x0: <pga::Motor>::ONE,
            value: |m: &pga::Motor| m.to_array().to_vec(),
        };
        #[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
        {
            let k = |m: &[f64; 8]| klein64::Motor::new(klein_order(*m));
            let klein = Variant {
                name: "klein",
                a: ma.iter().map(k).collect(),
                b: mb.iter().map(k).collect(),
                f: klein64::mul_mm,
                chain: |x, _, b| klein64::mul_mm(x, b),
                x0: klein64::Motor::new([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
                value: |m: &klein64::Motor| {
                    let v = m.values();
                    vec![v[0], v[1], v[2], v[3], v[5], v[6], v[7], v[4]]
                },
            };
            compare(&mut rows, "pga_motor_motor_f64", &simd, &klein, 1e-12, time);
        }
        compare(&mut rows, "pga_motor_motor_f64", &typed, &simd, 1e-12, time);
    }

    // PGA motor on a point, f32: `x = m[k] >> x` in the chain.
    {
        let simd = Variant {
            name: "simd",
            a: ma
                .iter()
                .map(|&m| pga_s::Motor::from_array(f32s(m)))
                .collect(),
            b: pts
                .iter()
                .map(|&p| pga_s::Point::from_array(f32s(p)))
                .collect(),
            f: |m, p| m >> p,
            chain: |x, m: pga_s::Motor<f32>, _| m >> x,
            x0: pga_s::Point::new(1.0, 0.1, 0.2, 0.3),
            value: |p: &pga_s::Point<f32>| wide(p.to_array()),
        };
        let typed = Variant {
            name: "typed",
            a: ma
                .iter()
                .map(|&m| pga::Motor::from_array(f32s(m)))
                .collect(),
            b: pts
                .iter()
                .map(|&p| pga::Point::from_array(f32s(p)))
                .collect(),
            f: |m, p| m >> p,
            chain: |x, m: pga::Motor<f32>, _| m >> x,
            x0: pga::Point::new(1.0, 0.1, 0.2, 0.3),
            value: |p: &pga::Point<f32>| wide(p.to_array()),
        };
        #[cfg(target_arch = "x86_64")]
        {
            let klein = Variant {
                name: "klein",
                a: ma
                    .iter()
                    .map(|m| klein32::Motor::new(f32s(klein_order(*m))))
                    .collect(),
                b: pts.iter().map(|&p| klein32::Point::new(f32s(p))).collect(),
                f: klein32::apply,
                chain: |x, m, _| klein32::apply(m, x),
                x0: klein32::Point::new([1.0, 0.1, 0.2, 0.3]),
                value: |p: &klein32::Point| wide(p.values()),
            };
            compare(&mut rows, "pga_motor_point_f32", &simd, &klein, 1e-3, time);
        }
        compare(&mut rows, "pga_motor_point_f32", &typed, &simd, 1e-3, time);
    }

    // PGA motor on a point, f64.
    {
        let simd = Variant {
            name: "simd",
            a: ma.iter().map(|&m| pga_s::Motor::from_array(m)).collect(),
            b: pts.iter().map(|&p| pga_s::Point::from_array(p)).collect(),
            f: |m, p| m >> p,
            chain: |x, m: pga_s::Motor, _| m >> x,
            x0: pga_s::Point::new(1.0, 0.1, 0.2, 0.3),
            value: |p: &pga_s::Point| p.to_array().to_vec(),
        };
        let typed = Variant {
            name: "typed",
            a: ma.iter().map(|&m| pga::Motor::from_array(m)).collect(),
            b: pts.iter().map(|&p| pga::Point::from_array(p)).collect(),
            f: |m, p| m >> p,
            chain: |x, m: pga::Motor, _| m >> x,
            x0: pga::Point::new(1.0, 0.1, 0.2, 0.3),
            value: |p: &pga::Point| p.to_array().to_vec(),
        };
        #[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
        {
            let klein = Variant {
                name: "klein",
                a: ma
                    .iter()
                    .map(|m| klein64::Motor::new(klein_order(*m)))
                    .collect(),
                b: pts.iter().map(|&p| klein64::Point::new(p)).collect(),
                f: klein64::apply,
                chain: |x, m, _| klein64::apply(m, x),
                x0: klein64::Point::new([1.0, 0.1, 0.2, 0.3]),
                value: |p: &klein64::Point| p.values().to_vec(),
            };
            compare(&mut rows, "pga_motor_point_f64", &simd, &klein, 1e-10, time);
        }
        compare(&mut rows, "pga_motor_point_f64", &typed, &simd, 1e-10, time);
    }

    // Conformal motor ∘ motor, f64 and f32.
    let ca: Vec<[f64; 8]> = ma.iter().map(|&m| cga_motor(m)).collect();
    let cb: Vec<[f64; 8]> = mb.iter().map(|&m| cga_motor(m)).collect();
    {
        let simd = Variant {
            name: "simd",
            a: ca.iter().map(|&m| cga_s::Motor::from_array(m)).collect(),
            b: cb.iter().map(|&m| cga_s::Motor::from_array(m)).collect(),
            f: |a, b| a * b,
            chain: |x: cga_s::Motor, _, b| x * b,
            x0: <cga_s::Motor>::ONE,
            value: |m: &cga_s::Motor| m.to_array().to_vec(),
        };
        let typed = Variant {
            name: "typed",
            a: ca.iter().map(|&m| cga::Motor::from_array(m)).collect(),
            b: cb.iter().map(|&m| cga::Motor::from_array(m)).collect(),
            f: |a, b| a * b,
            chain: |x: cga::Motor, _, b| x * b,
            x0: <cga::Motor>::ONE,
            value: |m: &cga::Motor| m.to_array().to_vec(),
        };
        #[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
        {
            let k = |m: &[f64; 8]| klein64::Motor::new(cga_to_klein(*m));
            let klein = Variant {
                name: "klein",
                a: ca.iter().map(k).collect(),
                b: cb.iter().map(k).collect(),
                f: klein64::mul_mm,
                chain: |x, _, b| klein64::mul_mm(x, b),
                x0: klein64::Motor::new([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
                value: |m: &klein64::Motor| {
                    let v = m.values();
                    cga_motor([v[0], v[1], v[2], v[3], v[5], v[6], v[7], v[4]]).to_vec()
                },
            };
            compare(&mut rows, "cga_motor_motor_f64", &simd, &klein, 1e-12, time);
        }
        compare(&mut rows, "cga_motor_motor_f64", &typed, &simd, 1e-12, time);
    }
    {
        let simd = Variant {
            name: "simd",
            a: ca
                .iter()
                .map(|&m| cga_s::Motor::from_array(f32s(m)))
                .collect(),
            b: cb
                .iter()
                .map(|&m| cga_s::Motor::from_array(f32s(m)))
                .collect(),
            f: |a, b| a * b,
            chain: |x: cga_s::Motor<f32>, _, b| x * b,
            x0: cga_s::Motor::<f32>::ONE,
            value: |m: &cga_s::Motor<f32>| wide(m.to_array()),
        };
        let typed = Variant {
            name: "typed",
            a: ca
                .iter()
                .map(|&m| cga::Motor::from_array(f32s(m)))
                .collect(),
            b: cb
                .iter()
                .map(|&m| cga::Motor::from_array(f32s(m)))
                .collect(),
            f: |a, b| a * b,
            chain: |x: cga::Motor<f32>, _, b| x * b,
            x0: cga::Motor::<f32>::ONE,
            value: |m: &cga::Motor<f32>| wide(m.to_array()),
        };
        #[cfg(target_arch = "x86_64")]
        {
            let k = |m: &[f64; 8]| klein32::Motor::new(f32s(cga_to_klein(*m)));
            let klein = Variant {
                name: "klein",
                a: ca.iter().map(k).collect(),
                b: cb.iter().map(k).collect(),
                f: klein32::mul_mm,
                chain: |x, _, b| klein32::mul_mm(x, b),
                x0: klein32::Motor::new([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
                value: |m: &klein32::Motor| {
                    let v = m.values().map(f64::from);
                    cga_motor([v[0], v[1], v[2], v[3], v[5], v[6], v[7], v[4]]).to_vec()
                },
            };
            compare(&mut rows, "cga_motor_motor_f32", &simd, &klein, 2e-4, time);
        }
        compare(&mut rows, "cga_motor_motor_f32", &typed, &simd, 2e-4, time);
    }
    if !time {
        eprintln!("simd: every variant agrees");
        return;
    }
    let mut md = String::from(
        "| group | regime | A | B | A ns | B ns | A/B median | IQR |\n| --- | --- | --- | --- | ---: | ---: | ---: | --- |\n",
    );
    for (g, r, a, b, v) in &rows {
        md.push_str(&format!(
            "| {g} | {r} | {a} | {b} | {:.2} | {:.2} | {:.3} | {:.3}–{:.3} |\n",
            v[0], v[1], v[2], v[3], v[4]
        ));
    }
    md.push_str(&format!(
        "\nRUSTFLAGS = `{}`; 401 rounds (single: 2000-call blocks; batch and chain: 20 blocks of {LEN}, times per product).\n",
        std::env::var("RUSTFLAGS").unwrap_or_default()
    ));
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"))
        .join("criterion");
    let _ = std::fs::create_dir_all(&dir);
    std::fs::write(dir.join("simd.md"), &md).expect("writing target/criterion/simd.md");
    print!("{md}");
}
