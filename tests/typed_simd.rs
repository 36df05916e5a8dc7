//! `#[simd]` types: the lane-wise kernels against the scalar code and the dense
//! multivector.
//!
//! Each algebra is declared twice, with and without `#[simd]` (same types, same order),
//! so that the same values can be multiplied by the kernel and by the scalar code:
//! without FMA the two agree bit for bit (the kernels sum in the scalar code's order),
//! with `target_feature = "fma"` to a few units in the last place. The `#[simd]`
//! algebras also go through the exhaustive typed-vs-dense checks in `f64` and in `i64`
//! (which runs the scalar code: exact), and `>>` of real versors against the dense
//! `a b ã`.

#[macro_use]
mod typed_common;

use ga::Geometric;
use typed_common::*;

macro_rules! pga_decl {
    ($name:ident $(, #[$simd:ident])?) => {
        ga::algebra! {
            /// Projective 3D, `e0` first, in the benchmark's layout.
            pub mod $name {
                basis = [e0 = 0, e1 = 1, e2 = 1, e3 = 1];
                types {
                    Scalar = [1];
                    $(#[$simd])? Vector = [e0, e1, e2, e3];
                    $(#[$simd])? Bivector = [e01, e02, e03, e23, e31, e12];
                    $(#[$simd])? Point = [e123, e032, e013, e021];
                    $(#[$simd])? #[versor] Translator = [1, e01, e02, e03];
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
                    $(#[$simd])? Line = [e12, e13, e23, e1i, e2i, e3i];
                    $(#[$simd])? #[versor] Rotor = [1, e12, e13, e23];
                    $(#[$simd])? #[versor] Translator = [1, e1i, e2i, e3i];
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

typed_impls!(pga_s; Scalar, Vector, Bivector, Point, Translator, Motor);
typed_impls!(cga_s; Scalar, Point, Line, Rotor, Translator, Motor);

const SAMPLES: usize = 12;

/// Whether two results agree: bit for bit without FMA (`exact`), else to 16 `eps`
/// times `scale`, a bound on the magnitude of the terms summed.
fn agree(simd: &[f64], scalar: &[f64], (exact, scale): (bool, f64), eps: f64, what: &str) {
    assert_eq!(simd.len(), scalar.len(), "{what}");
    for (k, (x, y)) in simd.iter().zip(scalar).enumerate() {
        if !exact || cfg!(target_feature = "fma") {
            assert!(
                (x - y).abs() <= 16.0 * eps * scale,
                "{what}[{k}]: {x} vs {y}"
            );
        } else {
            assert_eq!(x, y, "{what}[{k}]: not the scalar value");
        }
    }
}

/// `$e` on the `#[simd]` values and on the scalar ones, over random float inputs of
/// both precisions, the outputs compared with [`agree`] (`$how`).
macro_rules! twin_check {
    ($rng:expr, $ms:ident, $m:ident, $a:ident, $b:ident, $how:expr, |$x:ident, $y:ident| $e:expr) => {{
        for _ in 0..SAMPLES {
            let ca: Vec<f64> = $rng.floats(<$m::$a>::BLADES.len(), 2.0);
            let cb: Vec<f64> = $rng.floats(<$m::$b>::BLADES.len(), 2.0);
            let what = concat!(stringify!($ms), ": ", stringify!($a), " ∘ ", stringify!($b));
            // f64
            let ($x, $y) = (
                $ms::$a::<f64>::from_array(ca.clone().try_into().unwrap()),
                $ms::$b::<f64>::from_array(cb.clone().try_into().unwrap()),
            );
            let s = $e.to_array().to_vec();
            let ($x, $y) = (
                $m::$a::<f64>::from_array(ca.clone().try_into().unwrap()),
                $m::$b::<f64>::from_array(cb.clone().try_into().unwrap()),
            );
            let r = $e.to_array().to_vec();
            agree(&s, &r, $how, f64::EPSILON, what);
            // f32
            let (fa, fb): (Vec<f32>, Vec<f32>) = (
                ca.iter().map(|&v| v as f32).collect(),
                cb.iter().map(|&v| v as f32).collect(),
            );
            let ($x, $y) = (
                $ms::$a::<f32>::from_array(fa.clone().try_into().unwrap()),
                $ms::$b::<f32>::from_array(fb.clone().try_into().unwrap()),
            );
            let s: Vec<f64> = $e.to_array().iter().map(|&v| f64::from(v)).collect();
            let ($x, $y) = (
                $m::$a::<f32>::from_array(fa.clone().try_into().unwrap()),
                $m::$b::<f32>::from_array(fb.clone().try_into().unwrap()),
            );
            let r: Vec<f64> = $e.to_array().iter().map(|&v| f64::from(v)).collect();
            agree(&s, &r, $how, f64::from(f32::EPSILON), what);
        }
    }};
}

#[test]
fn pga_kernels_equal_the_scalar_code() {
    let mut rng = Rng::new(0x5149);
    macro_rules! products {
        ($($a:ident * $b:ident),+) => {$(
            twin_check!(rng, pga_s, pga, $a, $b, (true, 64.0), |x, y| x.geometric(y));
        )+};
    }
    products!(
        Motor * Motor,
        Motor * Translator,
        Translator * Motor,
        Vector * Vector,
        Vector * Point,
        Point * Point,
        Bivector * Bivector,
        Motor * Bivector,
        Bivector * Motor
    );
    // `>>` on arbitrary values of the versor type: the scalar closed form on the lane
    // layout (its fields in another order).
    macro_rules! applies {
        ($($a:ident >> $b:ident),+) => {$(
            twin_check!(rng, pga_s, pga, $a, $b, (true, 64.0), |x, y| x >> y);
        )+};
    }
    applies!(
        Motor >> Point,
        Motor >> Vector,
        Motor >> Bivector,
        Motor >> Motor,
        Translator >> Point
    );
}

#[test]
fn cga_kernels_equal_the_scalar_code() {
    let mut rng = Rng::new(0xc9a5);
    macro_rules! products {
        ($($a:ident * $b:ident),+) => {$(
            twin_check!(rng, cga_s, cga, $a, $b, (true, 64.0), |x, y| x.geometric(y));
        )+};
    }
    products!(
        Motor * Motor,
        Rotor * Rotor,
        Translator * Rotor,
        Rotor * Translator,
        Motor * Rotor,
        Line * Line
    );
    macro_rules! applies {
        ($($a:ident >> $b:ident),+) => {$(
            twin_check!(rng, cga_s, cga, $a, $b, (true, 64.0), |x, y| x >> y);
        )+};
    }
    applies!(
        Motor >> Point,
        Motor >> Line,
        Motor >> Motor,
        Rotor >> Point
    );
}

/// Every product, operator and sum of the `#[simd]` algebras against the dense
/// product, with the result types: in `f64` (the kernels; integer values, so exact
/// with or without FMA) and in `i64` (the scalar code).
#[test]
fn simd_algebras_against_dense() {
    let mut rng = Rng::new(0x51d0);
    let types = type_table!(pga_s, f64; Scalar, Vector, Bivector, Point, Translator, Motor);
    let n = check_all_pairs!(pga_s, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Point, Translator, Motor);
    let types = type_table!(pga_s, i64; Scalar, Vector, Bivector, Point, Translator, Motor);
    let n = n + check_all_pairs!(pga_s, i64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Point, Translator, Motor);
    let types = type_table!(cga_s, f64; Scalar, Point, Line, Rotor, Translator, Motor);
    let n = n + check_all_pairs!(cga_s, f64, &mut rng, SAMPLES, &types;
        Scalar, Point, Line, Rotor, Translator, Motor);
    let types = type_table!(cga_s, i64; Scalar, Point, Line, Rotor, Translator, Motor);
    let n = n + check_all_pairs!(cga_s, i64, &mut rng, SAMPLES, &types;
        Scalar, Point, Line, Rotor, Translator, Motor);
    assert!(n > 1000, "{n} comparisons");
}

/// `m >> x` of real versors (products of integer vectors, composed through the
/// kernels) equals the dense `m x m̃` exactly.
#[test]
fn apply_of_versors_is_the_sandwich() {
    let mut rng = Rng::new(0xa991);
    let mut checks = 0;
    for _ in 0..SAMPLES {
        let v: Vec<pga_s::Vector> = (0..4)
            .map(|_| pga_s::Vector::from_array(rng.ints::<f64>(4, 3).try_into().unwrap()))
            .collect();
        let m: pga_s::Motor = (v[0] * v[1]) * (v[2] * v[3]);
        let p = pga_s::Point::from_array(rng.ints::<f64>(4, 4).try_into().unwrap());
        assert_eq!(
            (m >> p).to_dense(),
            pga_s::Point::from_dense(m.to_dense().sandwich(&p.to_dense())).to_dense(),
            "PGA motor >> point"
        );
        let l = pga_s::Bivector::from_array(rng.ints::<f64>(6, 4).try_into().unwrap());
        assert_eq!(
            (m >> l).to_dense(),
            m.to_dense().sandwich(&l.to_dense()),
            "PGA motor >> line"
        );
        let x: Vec<cga_s::Point> = (0..4)
            .map(|_| cga_s::Point::from_array(rng.ints::<f64>(5, 3).try_into().unwrap()))
            .collect();
        // A product of two vectors is a rotor-like even versor: use the motor type's part.
        let r: cga_s::Rotor = cga_s::Rotor::new(1.0, 2.0, -1.0, 3.0);
        let t: cga_s::Translator = cga_s::Translator::new(1.0, 2.0, -3.0, 1.0);
        let m: cga_s::Motor = t * r;
        for y in &x {
            assert_eq!(
                (m >> *y).to_dense(),
                m.to_dense().sandwich(&y.to_dense()),
                "CGA motor >> point"
            );
            checks += 1;
        }
        checks += 2;
    }
    assert!(checks > 0);
}

#[test]
fn simd_layout_keeps_the_api() {
    use std::mem::{align_of, size_of};
    // Lanes: aligned groups of four, padded.
    assert_eq!(
        (
            size_of::<pga_s::Motor<f32>>(),
            align_of::<pga_s::Motor<f32>>()
        ),
        (32, 16)
    );
    assert_eq!(size_of::<pga_s::Bivector<f32>>(), 32);
    assert_eq!(size_of::<cga_s::Point<f64>>(), 48);
    assert_eq!(size_of::<pga::Motor<f32>>(), 32);
    assert_eq!(align_of::<pga::Motor<f32>>(), 4);
    // The declared order everywhere in the API.
    assert_eq!(pga_s::Motor::<f64>::BLADES, pga::Motor::<f64>::BLADES);
    let c = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
    let m = pga_s::Motor::from_array(c);
    assert_eq!(m.to_array(), c);
    assert_eq!((m.scalar, m.e23, m.e01, m.e0123), (1.0, 2.0, 5.0, 8.0));
    assert_eq!(m, pga_s::Motor::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0));
    assert_eq!(
        m.to_dense().coeffs,
        pga::Motor::from_array(c).to_dense().coeffs,
        "the same multivector"
    );
    assert_eq!(format!("{m}"), format!("{}", pga::Motor::from_array(c)));
}
