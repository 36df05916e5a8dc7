//! Typed products against the dense multivector (see `typed_products.rs`), in more
//! signatures: G(4,1,0) in its orthonormal basis, spacetime G(1,3,0), the
//! quaternions G(0,2,0), the plane G(2,0,0), the dual numbers G(0,0,1) and the mixed
//! G(2,1,1). In `i64` too where the table is integral.

#[macro_use]
mod typed_common;

use ga::Commutator;
use typed_common::*;

ga::algebra! {
    /// Conformal 3D in the orthonormal basis: e4² = 1, e5² = −1.
    pub mod g410 {
        basis = (4, 1, 0);
        types {
            Scalar = [1];
            Vector = [e1, e2, e3, e4, e5];
            Bivector = [e12, e13, e14, e15, e23, e24, e25, e34, e35, e54];
            Trivector = [e123, e124, e125, e134, e135, e145, e234, e235, e245, e345];
            Quadvector = [e1234, e1235, e1245, e1345, e2345];
            Pseudoscalar = [e12345];
            #[versor] Even = [1, e12, e13, e14, e15, e23, e24, e25, e34, e35, e45,
                              e1234, e1235, e1245, e1345, e2345];
            #[versor] Odd = [e1, e2, e3, e4, e5, e123, e124, e125, e134, e135, e145,
                             e234, e235, e245, e345, e12345];
        }
    }
}

ga::algebra! {
    /// Spacetime algebra: e1² = +1, e2² = e3² = e4² = −1.
    pub mod sta {
        basis = (1, 3, 0);
        types {
            Scalar = [1];
            Vector = [e1, e2, e3, e4];
            Bivector = [e12, e13, e14, e23, e42, e34];
            Trivector = [e123, e124, e134, e234];
            Pseudoscalar = [e1234];
            #[versor] Even = [1, e12, e13, e14, e23, e24, e34, e1234];
            #[versor] Odd = [e1, e2, e3, e4, e123, e124, e134, e234];
            /// A boost along e2: e12² = +1.
            #[versor] Boost = [1, e12];
        }
    }
}

ga::algebra! {
    /// The quaternions as the even part of G(0,2,0): e1² = e2² = −1.
    pub mod quat {
        basis = (0, 2, 0);
        types {
            Scalar = [1];
            Vector = [e1, e2];
            Bivector = [e12];
            /// The same blade as `Bivector`, with the opposite sign.
            Dual = [e21];
            #[versor] Even = [1, e12];
            Full = [1, e1, e2, e12];
        }
    }
}

ga::algebra! {
    /// The Euclidean plane.
    pub mod g2 {
        basis = (2, 0, 0);
        types {
            Scalar = [1];
            E1 = [e1];
            Vector = [e1, e2];
            Bivector = [e21];
            #[versor] Rotor = [1, e12];
            Full = [1, e1, e2, e12];
        }
    }
}

ga::algebra! {
    /// The dual numbers: one vector squaring to zero.
    pub mod g001 {
        basis = (0, 0, 1);
        types {
            Scalar = [1];
            Vector = [e1];
            Dual = [1, e1];
        }
    }
}

ga::algebra! {
    /// A mixed signature: e1² = e2² = 1, e3² = −1, e4² = 0.
    pub mod g211 {
        basis = (2, 1, 1);
        types {
            Scalar = [1];
            Vector = [e1, e2, e3, e4];
            Bivector = [e12, e13, e14, e23, e24, e43];
            Trivector = [e123, e124, e134, e234];
            Pseudoscalar = [e4321];
            #[versor] Even = [1, e12, e13, e14, e23, e24, e34, e1234];
            #[versor] Odd = [e1, e2, e3, e4, e123, e124, e134, e234];
        }
    }
}

typed_impls!(g410; Scalar, Vector, Bivector, Trivector, Quadvector, Pseudoscalar, Even, Odd);
typed_impls!(sta; Scalar, Vector, Bivector, Trivector, Pseudoscalar, Even, Odd, Boost);
typed_impls!(quat; Scalar, Vector, Bivector, Dual, Even, Full);
typed_impls!(g2; Scalar, E1, Vector, Bivector, Rotor, Full);
typed_impls!(g001; Scalar, Vector, Dual);
typed_impls!(g211; Scalar, Vector, Bivector, Trivector, Pseudoscalar, Even, Odd);

const SAMPLES: usize = 12;

fn report(algebra: &str, scalar: &str, binary: usize, unary: usize) {
    eprintln!("{algebra} ({scalar}): {binary} binary checks, {unary} unary checks");
}

#[test]
fn g410_all_pairs_f64() {
    let mut rng = Rng::new(0x4100);
    let types = type_table!(g410, f64;
        Scalar, Vector, Bivector, Trivector, Quadvector, Pseudoscalar, Even, Odd);
    let bin = check_all_pairs!(g410, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Quadvector, Pseudoscalar, Even, Odd);
    let un = check_all_unary!(g410, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Quadvector, Pseudoscalar, Even, Odd);
    report("G(4,1,0) orthonormal", "f64", bin, un);
}

#[test]
fn sta_all_pairs_f64() {
    let mut rng = Rng::new(0x1300);
    let types = type_table!(sta, f64;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Even, Odd, Boost);
    let bin = check_all_pairs!(sta, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Even, Odd, Boost);
    let un = check_all_unary!(sta, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Even, Odd, Boost);
    report("G(1,3,0)", "f64", bin, un);
}

#[test]
fn quat_all_pairs() {
    let mut rng = Rng::new(0x0200);
    let types = type_table!(quat, f64; Scalar, Vector, Bivector, Dual, Even, Full);
    let bin = check_all_pairs!(quat, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Dual, Even, Full);
    let un = check_all_unary!(quat, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Dual, Even, Full);
    report("G(0,2,0)", "f64", bin, un);
    let types = type_table!(quat, i64; Scalar, Vector, Bivector, Dual, Even, Full);
    let bin = check_all_pairs!(quat, i64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Dual, Even, Full);
    let un = check_all_unary!(quat, i64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Dual, Even, Full);
    report("G(0,2,0)", "i64", bin, un);
}

#[test]
fn g2_all_pairs() {
    let mut rng = Rng::new(0x2000);
    let types = type_table!(g2, f64; Scalar, E1, Vector, Bivector, Rotor, Full);
    let bin = check_all_pairs!(g2, f64, &mut rng, SAMPLES, &types;
        Scalar, E1, Vector, Bivector, Rotor, Full);
    let un = check_all_unary!(g2, f64, &mut rng, SAMPLES, &types;
        Scalar, E1, Vector, Bivector, Rotor, Full);
    report("G(2,0,0)", "f64", bin, un);
    let types = type_table!(g2, i64; Scalar, E1, Vector, Bivector, Rotor, Full);
    let bin = check_all_pairs!(g2, i64, &mut rng, SAMPLES, &types;
        Scalar, E1, Vector, Bivector, Rotor, Full);
    let un = check_all_unary!(g2, i64, &mut rng, SAMPLES, &types;
        Scalar, E1, Vector, Bivector, Rotor, Full);
    report("G(2,0,0)", "i64", bin, un);
}

#[test]
fn dual_all_pairs() {
    let mut rng = Rng::new(0x0010);
    let types = type_table!(g001, f64; Scalar, Vector, Dual);
    let bin = check_all_pairs!(g001, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Dual);
    let un = check_all_unary!(g001, f64, &mut rng, SAMPLES, &types; Scalar, Vector, Dual);
    report("G(0,0,1)", "f64", bin, un);
    let types = type_table!(g001, i64; Scalar, Vector, Dual);
    let bin = check_all_pairs!(g001, i64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Dual);
    let un = check_all_unary!(g001, i64, &mut rng, SAMPLES, &types; Scalar, Vector, Dual);
    report("G(0,0,1)", "i64", bin, un);
}

#[test]
fn g211_all_pairs() {
    let mut rng = Rng::new(0x2110);
    let types = type_table!(g211, f64;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Even, Odd);
    let bin = check_all_pairs!(g211, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Even, Odd);
    let un = check_all_unary!(g211, f64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Even, Odd);
    report("G(2,1,1)", "f64", bin, un);
    let types = type_table!(g211, i64;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Even, Odd);
    let bin = check_all_pairs!(g211, i64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Even, Odd);
    let un = check_all_unary!(g211, i64, &mut rng, SAMPLES, &types;
        Scalar, Vector, Bivector, Trivector, Pseudoscalar, Even, Odd);
    report("G(2,1,1)", "i64", bin, un);
}

/// The typed `i64` commutator against the `f64` dense one: exact, since an
/// orthonormal table's commutator coefficients are integers.
#[test]
fn i64_commutator_against_f64_dense() {
    let mut rng = Rng::new(0x2111);
    let mut n = 0;
    for _ in 0..200 {
        let a: Vec<i64> = rng.ints(8, 4);
        let b: Vec<i64> = rng.ints(8, 4);
        let (x, y) = (g211::Even::from_coeffs(&a), g211::Odd::from_coeffs(&b));
        let got = x.commutator(y).to_dense();
        let xf = g211::Even::<f64>::from_coeffs(&a.iter().map(|&v| v as f64).collect::<Vec<_>>());
        let yf = g211::Odd::<f64>::from_coeffs(&b.iter().map(|&v| v as f64).collect::<Vec<_>>());
        let want = xf
            .to_dense()
            .product(ga::Product::Commutator, &yf.to_dense());
        let got: Vec<f64> = got.coeffs.iter().map(|&c| c as f64).collect();
        assert_eq!(got, want.coeffs.to_vec());
        n += 1;
    }
    let e = sta::Bivector::<i64>::new(1, 2, 3, 4, 5, 6);
    let f = sta::Bivector::<i64>::new(-1, 0, 2, 1, -3, 2);
    let got = e.commutator(f).to_dense();
    let ef = sta::Bivector::<f64>::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
    let ff = sta::Bivector::<f64>::new(-1.0, 0.0, 2.0, 1.0, -3.0, 2.0);
    let want = ef.commutator(ff).to_dense();
    assert_eq!(got.coeffs.map(|c| c as f64).to_vec(), want.coeffs.to_vec());
    eprintln!("i64 commutator: {} checks", n + 1);
}

/// The dense `i64` commutator, the reference of the `i64` checks, is exact: it divides
/// `ab − ba` by two rather than multiplying by a truncated `1/2`.
#[test]
fn dense_commutator_is_exact_for_integers() {
    type G2 = ga::Multivector<i64, ga::Signature<2, 0, 0>, 4>;
    let e1 = G2::basis_blade(0b01);
    let e2 = G2::basis_blade(0b10);
    // e1 × e2 = (e1e2 − e2e1)/2 = e12.
    assert_eq!(
        e1.product(ga::Product::Commutator, &e2),
        G2::basis_blade(0b11)
    );
}

#[test]
fn result_types() {
    use ga::{LeftContraction, Regressive};
    // Spacetime: a vector times a vector is the even type; two bivectors'
    // commutator stays a bivector although their product has grades 0, 2, 4.
    let v = sta::Vector::new(1.0, 2.0, 3.0, 4.0);
    let w = sta::Vector::new(0.0, -1.0, 2.0, 1.0);
    let _: sta::Even = v * w;
    let b = sta::Bivector::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
    let c = sta::Bivector::new(-1.0, 0.0, 2.0, 1.0, -3.0, 2.0);
    let _: sta::Even = b * c;
    let _: sta::Bivector = b.commutator(c);
    let _: sta::Vector = b.left_contraction(sta::Trivector::new(1.0, 2.0, 3.0, 4.0));
    // A boost times a boost stays a boost (e12 commutes with itself).
    let k = sta::Boost::new(2.0, 1.0);
    let _: sta::Boost = k * k;
    // Quaternions: the bivector has two declared types; the first wins.
    let i = quat::Dual::new(1.0);
    let _: quat::Bivector = i + i;
    let _: quat::Even = quat::Vector::new(1.0, 2.0) * quat::Vector::new(3.0, 4.0);
    // Dual numbers: e1 e1 = 0 identically, so vector * vector is the scalar type
    // (the smallest) and zero; dual * dual stays dual.
    let e = g001::Vector::new(3.0);
    let z: g001::Scalar = e * e;
    assert_eq!(z, g001::Scalar::zero());
    let d = g001::Dual::new(1.0, 2.0);
    let _: g001::Dual = d * d;
    // The plane: two vectors join (regressive) in a scalar.
    let _: g2::Scalar = g2::Vector::new(1.0, 2.0).regressive(g2::Vector::new(3.0, 4.0));
    let _: g2::Vector = g2::E1::new(1.0) + g2::Vector::new(0.0, 1.0);
    // G(2,1,1): the degenerate e4 makes e4 e4 vanish, but e14 e24 = e12 e4e4... = 0
    // also: vectors in e4 alone multiply to zero.
    let p = g211::Pseudoscalar::new(1.0);
    let _: g211::Scalar = p * p;
    assert_eq!((p * p).scalar, 0.0);
}
