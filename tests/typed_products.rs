//! Typed products against the dense multivector, exhaustively: for every ordered
//! pair of declared types and every product, operator and sum, the typed result
//! equals the dense product of the same integer-valued values coefficient for
//! coefficient, and its type is the smallest declared type holding the blades the
//! product produces. Also every unary operation of every type.
//!
//! Algebras here: G(3,0,0); G(3,0,1) as `(3, 0, 1)`; PGA declared `e0, e1, e2, e3`
//! with reversed-order blade names; the conformal G(4,1,0) in the null basis.
//! (`typed_products_more.rs` has the others.)

#[macro_use]
mod typed_common;

use ga::{Commutator, LeftContraction};
use typed_common::*;

ga::algebra! {
    /// Euclidean 3D.
    pub mod g3 {
        basis = (3, 0, 0);
        types {
            Scalar = [1];
            Vector = [e1, e2, e3];
            /// `e31` is stored: the coefficient of e3∧e1 = −e13.
            Bivector = [e23, e31, e12];
            Trivector = [e123];
            /// The same blade set as `Trivector`, declared later, with the opposite sign.
            Volume = [e321];
            #[versor] Rotor = [1, e23, e31, e12];
            #[versor] Odd = [e1, e2, e3, e123];
            Para = [1, e1, e2, e3];
        }
    }
}

ga::algebra! {
    /// Projective 3D in the default order: `e4` is the degenerate vector.
    pub mod g301 {
        basis = (3, 0, 1);
        types {
            Scalar = [1];
            Vector = [e1, e2, e3, e4];
            Bivector = [e41, e42, e43, e23, e31, e12];
            Trivector = [e123, e124, e134, e234];
            Pseudoscalar = [e1234];
            #[versor] Motor = [1, e12, e13, e14, e23, e24, e34, e1234];
            Ideal = [e14, e24, e34];
            #[versor] Translator = [1, e14, e24, e34];
        }
    }
}

ga::algebra! {
    /// Projective 3D with the degenerate vector first, as PGA is usually written.
    pub mod pga {
        basis = [e0 = 0, e1 = 1, e2 = 1, e3 = 1];
        types {
            Scalar = [1];
            Vector = [e0, e1, e2, e3];
            Bivector = [e01, e02, e03, e12, e31, e23];
            Trivector = [e021, e013, e032, e123];
            Pseudoscalar = [e0123];
            #[versor] Motor = [1, e01, e02, e03, e12, e31, e23, e0123];
            #[versor] Translator = [1, e01, e02, e03];
            #[versor] OddVersor = [e0, e1, e2, e3, e021, e013, e032, e123];
        }
    }
}

ga::algebra! {
    /// Conformal GA in the null basis (the declaration of `typed_smoke.rs`).
    pub mod cga {
        orthonormal = [e1 = 1, e2 = 1, e3 = 1, e4 = 1, e5 = -1];
        basis = [eo = (e5 - e4) / 2, e1, e2, e3, ei = e4 + e5];
        types {
            Scalar = [1];
            Point = [eo, e1, e2, e3, ei];
            DualSphere = [eo, e1, e2, e3, ei];
            DualPlane = [e1, e2, e3, ei];
            FlatPoint = [e1i, e2i, e3i, eoi];
            Line = [e12, e13, e23, e1i, e2i, e3i];
            PointPair = [eo1, eo2, eo3, eoi, e12, e13, e23, e1i, e2i, e3i];
            Circle = [eo12, eo13, eo23, eo1i, eo2i, eo3i, e123, e12i, e13i, e23i];
            Sphere = [eo123, eo12i, eo13i, eo23i, e123i];
            Pseudoscalar = [eo123i];
            #[versor] Rotor = [1, e12, e13, e23];
            #[versor] Translator = [1, e1i, e2i, e3i];
            #[versor] Motor = [1, e12, e13, e23, e1i, e2i, e3i, e123i];
            #[versor] EvenVersor = [1, eo1, eo2, eo3, eoi, e12, e13, e23, e1i, e2i, e3i, eo123, eo12i, eo13i, eo23i, e123i];
            #[versor] OddVersor = [eo, e1, e2, e3, ei, eo12, eo13, eo23, eo1i, eo2i, eo3i, e123, e12i, e13i, e23i, eo123i];
        }
    }
}

typed_impls!(g3; Scalar, Vector, Bivector, Trivector, Volume, Rotor, Odd, Para);
typed_impls!(g301; Scalar, Vector, Bivector, Trivector, Pseudoscalar, Motor, Ideal, Translator);
typed_impls!(pga; Scalar, Vector, Bivector, Trivector, Pseudoscalar, Motor, Translator, OddVersor);
typed_impls!(cga; Scalar, Point, DualSphere, DualPlane, FlatPoint, Line, PointPair, Circle, Sphere,
    Pseudoscalar, Rotor, Translator, Motor, EvenVersor, OddVersor);

const SAMPLES: usize = 12;

fn report(algebra: &str, scalar: &str, binary: usize, unary: usize) {
    eprintln!("{algebra} ({scalar}): {binary} binary checks, {unary} unary checks");
}

#[test]
fn g3_all_pairs_f64() {
    let mut rng = Rng::new(0x6300);
    let types = type_table!(g3, f64; Scalar, Vector, Bivector, Trivector, Volume, Rotor, Odd, Para);
    let bin = check_all_pairs!(g3, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Volume, Rotor, Odd, Para);
    let un = check_all_unary!(g3, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Volume, Rotor, Odd, Para);
    report("G(3,0,0)", "f64", bin, un);
}

#[test]
fn g3_all_pairs_i64() {
    let mut rng = Rng::new(0x6301);
    let types = type_table!(g3, i64; Scalar, Vector, Bivector, Trivector, Volume, Rotor, Odd, Para);
    let bin = check_all_pairs!(g3, i64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Volume, Rotor, Odd, Para);
    let un = check_all_unary!(g3, i64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Volume, Rotor, Odd, Para);
    report("G(3,0,0)", "i64", bin, un);
}

#[test]
fn g301_all_pairs_f64() {
    let mut rng = Rng::new(0x6310);
    let types = type_table!(g301, f64;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Motor, Ideal, Translator);
    let bin = check_all_pairs!(g301, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Motor, Ideal, Translator);
    let un = check_all_unary!(g301, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Motor, Ideal, Translator);
    report("G(3,0,1)", "f64", bin, un);
}

#[test]
fn pga_all_pairs_f64() {
    let mut rng = Rng::new(0x6320);
    let types = type_table!(pga, f64;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Motor, Translator, OddVersor);
    let bin = check_all_pairs!(pga, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Motor, Translator, OddVersor);
    let un = check_all_unary!(pga, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Motor, Translator, OddVersor);
    report("PGA e0 first", "f64", bin, un);
}

#[test]
fn cga_all_pairs_f64() {
    let mut rng = Rng::new(0x6410);
    let types = type_table!(cga, f64; Scalar, Point, DualSphere, DualPlane, FlatPoint, Line,
        PointPair, Circle, Sphere, Pseudoscalar, Rotor, Translator, Motor, EvenVersor, OddVersor);
    let bin = check_all_pairs!(cga, f64, &mut rng, SAMPLES, &types;
        Scalar, Point, DualSphere, DualPlane, FlatPoint, Line, PointPair, Circle, Sphere,
        Pseudoscalar, Rotor, Translator, Motor, EvenVersor, OddVersor);
    let un = check_all_unary!(cga, f64, &mut rng, SAMPLES, &types;
        Scalar, Point, DualSphere, DualPlane, FlatPoint, Line, PointPair, Circle, Sphere,
        Pseudoscalar, Rotor, Translator, Motor, EvenVersor, OddVersor);
    report("G(4,1,0) null basis", "f64", bin, un);
}

// ---------------------------------------------------------------------------------
// Result types where they matter, pinned with type annotations
// ---------------------------------------------------------------------------------

#[test]
fn g3_result_types() {
    use g3::*;
    let a = Vector::new(1.0, 2.0, 3.0);
    let b = Vector::new(-2.0, 1.0, 4.0);
    // vector * vector: scalar + bivector, the even type.
    let r: Rotor = a * b;
    assert_eq!(r.to_dense(), a.to_dense() * b.to_dense());
    // vector ^ vector: a bivector; vector | vector and a ⌋ b: a scalar.
    let _: Bivector = a ^ b;
    let _: Scalar = a | b;
    let _: Scalar = a.left_contraction(b);
    // Three vectors wedge to the trivector declared first, not to `Volume`.
    let t: Trivector = (a ^ b) ^ Vector::new(0.0, 1.0, -1.0);
    assert_eq!(t.e123, -(Volume::from(t)).e321);
    // Terms that cancel identically do not widen the type: by grades alone the
    // commutator of two bivectors could have grades 0 and 2 (and a vector's with a
    // vector grades 0 and 2), but the scalar parts cancel.
    let p = Bivector::new(1.0, -2.0, 3.0);
    let q = Bivector::new(2.0, 5.0, -1.0);
    let c: Bivector = p.commutator(q);
    assert_eq!(
        c.to_dense(),
        p.to_dense().product(ga::Product::Commutator, &q.to_dense())
    );
    let _: Bivector = a.commutator(b);
    // A bivector's commutator with a vector is a vector (the trivector part cancels).
    let _: Vector = p.commutator(a);
    // The regressive product of two bivectors (planes through the origin) is a vector.
    let _: Vector = p & q;
    // A sum of nested types is the larger one: vector + paravector is the paravector.
    let para = Para::new(2.0, 1.0, 0.0, -1.0);
    let _: Para = a + para;
    let _: Para = para - a;
    // A product no declared type holds is dense: vector * paravector has grades 0, 1, 2.
    let d: g3::Dense = a * para;
    assert_eq!(d, a.to_dense() * para.to_dense());
}

#[test]
fn pga_result_types() {
    use pga::*;
    let a = Bivector::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
    let b = Bivector::new(-1.0, 0.5, 2.0, -3.0, 1.0, 2.0);
    // bivector * bivector: scalar, bivector and pseudoscalar — the motor.
    let _: Motor = a * b;
    // The product of two translators stays a translator: the e0i e0j terms vanish
    // identically since e0² = 0.
    let t = Translator::new(1.0, 2.0, 3.0, 4.0);
    let u = Translator::new(1.0, -1.0, 0.5, 2.0);
    let tu: Translator = t * u;
    assert_eq!(tu.to_dense(), t.to_dense() * u.to_dense());
    // A motor times a motor is a motor.
    let m = Motor::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0);
    let _: Motor = m * m;
    // Two planes meet (wedge) in a line, two points join (regressive) in a line.
    let p1 = Vector::new(1.0, 1.0, 0.0, 0.0);
    let p2 = Vector::new(2.0, 0.0, 1.0, 0.0);
    let _: Bivector = p1 ^ p2;
    let x = Trivector::new(1.0, 2.0, 3.0, 1.0);
    let y = Trivector::new(0.0, 1.0, 0.0, 1.0);
    let l: Bivector = x & y;
    assert_eq!(l.to_dense(), x.to_dense() & y.to_dense());
    // Two planes multiply to scalar + bivectors, which only `Motor` holds.
    let _: Motor = p1 * p2;
}

#[test]
fn g301_degenerate_products_vanish_identically() {
    use g301::*;
    // Ideal lines are e_i ∧ e4 with e4² = 0: every product of two of them vanishes
    // identically, so its type is the smallest declared type (`Scalar`, the first of
    // the one-blade types) and it is zero.
    let a = Ideal::new(1.0, 2.0, 3.0);
    let b = Ideal::new(-4.0, 5.0, 6.0);
    let z: Scalar = a * b;
    assert_eq!(z, Scalar::zero());
    let _: Scalar = a | b;
    // Their commutator too: the even subalgebra of translations is commutative.
    let _: Scalar = a.commutator(b);
}

#[test]
fn cga_result_types() {
    use cga::*;
    let x = Point::new(1.0, 2.0, 3.0, 4.0, 5.0);
    let y = Point::new(1.0, -1.0, 0.0, 2.0, 3.0);
    // Point and DualSphere have the same blades: results go to the first declared.
    let _: Point = x + DualSphere::new(1.0, 1.0, 1.0, 1.0, 1.0);
    let _: PointPair = x ^ y;
    let _: Scalar = x | y;
    // A translator times a translator is a translator: e_i∞ e_j∞ = 0 in the null basis.
    let t = Translator::new(1.0, 2.0, 3.0, 4.0);
    let u = Translator::new(1.0, -1.0, 1.0, 2.0);
    let tu: Translator = t * u;
    assert_eq!(tu.to_dense(), t.to_dense() * u.to_dense());
    // The commutator of two flat points ei ∧ (…) vanishes (ei² = 0 and eo∧ei terms
    // cancel) except in the flat-point blades.
    let f = FlatPoint::new(1.0, 2.0, 3.0, 4.0);
    let g = FlatPoint::new(0.0, -1.0, 2.0, 1.0);
    let fg = f.commutator(g);
    assert_eq!(
        fg.to_dense(),
        f.to_dense().product(ga::Product::Commutator, &g.to_dense())
    );
    let _: FlatPoint = fg;
    // A rotor times a rotor stays a rotor; a rotor times a translator is a motor.
    let r = Rotor::new(1.0, 2.0, 3.0, 4.0);
    let _: Rotor = r * r;
    let _: Motor = r * t;
}

#[test]
fn reversed_blade_names_flip_the_sign() {
    // A declared `e31` stores the coefficient of e3∧e1 = −e13.
    let b = g3::Bivector::new(1.0, 2.0, 3.0);
    let d = b.to_dense();
    assert_eq!((d[0b110], d[0b101], d[0b011]), (1.0, -2.0, 3.0));
    assert_eq!(g3::Bivector::from_dense(d), b);
    let v = g3::Volume::new(1.0);
    assert_eq!(v.to_dense()[0b111], -1.0);
    // PGA: e021 = e0∧e2∧e1 = −e012; e013 = +e013; e032 = −e023.
    let t = pga::Trivector::new(1.0, 2.0, 3.0, 4.0);
    let d = t.to_dense();
    assert_eq!(
        (d[0b0111], d[0b1011], d[0b1101], d[0b1110]),
        (-1.0, 2.0, -3.0, 4.0)
    );
    // G(3,0,1): e41 = −e14.
    let l = g301::Bivector::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    assert_eq!(l.to_dense()[0b1001], -1.0);
}
