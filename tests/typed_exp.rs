//! `exp` of bivectors and `log` of simple rotors in split and degenerate signatures,
//! against a scaled-and-squared Taylor series of the dense multivector (`f64`).
//!
//! The invariants `λ₁,₂` of `B = B₁ + B₂` (`Bᵢ² = λᵢ`) are real in Euclidean,
//! Lorentzian and degenerate signatures but can be complex conjugates in G(2,2,0) and
//! G(3,3,0); the samples below cover both (counted), and repeated and zero invariants.
//! In G(3,3,0) the general bivector has three invariants, where the generated `exp` is
//! refused at expansion time (checked at compile time below); types with two
//! invariants keep it.
//!
//! Bounded: about four hundred random cases in all.

#[macro_use]
mod typed_common;

use typed_common::*;

ga::algebra! {
    /// G(2,2,0): complex invariants.
    pub mod g22 {
        basis = [e1 = 1, e2 = 1, e3 = -1, e4 = -1];
        products = [geometric];
        types {
            Scalar = [1];
            Bivector = [e12, e13, e14, e23, e24, e34];
            Even = [1, e12, e13, e14, e23, e24, e34, e1234];
            /// A rotation: `e12² = −1`.
            #[versor] Rotor = [1, e12];
            /// A boost: `e13² = +1`.
            #[versor] Boost = [1, e13];
            /// The even subalgebra of `e1, e2, e3` (signature (2,1)): `B²` a scalar of
            /// either sign.
            #[versor] Lorentz = [1, e12, e13, e23];
            Sub3 = [e12, e13, e23];
        }
    }
}

ga::algebra! {
    /// G(3,3,0): three invariants in general.
    pub mod g33 {
        basis = [e1 = 1, e2 = 1, e3 = 1, e4 = -1, e5 = -1, e6 = -1];
        products = [geometric];
        types {
            Scalar = [1];
            /// Every bivector: three invariants, no `exp`.
            Bivector = [e12, e13, e14, e15, e16, e23, e24, e25, e26, e34, e35, e36, e45, e46, e56];
            /// The bivectors of `e1, e2, e4, e5` (signature (2,2)).
            Split = [e12, e14, e15, e24, e25, e45];
            SplitEven = [1, e12, e14, e15, e24, e25, e45, e1245];
            /// so(2,1) ⊕ so(1,2) on `e1, e2, e4` and `e3, e5, e6`: `β` has nine blades and
            /// `β²` is a scalar only once `β = B ∧ B` is substituted.
            Pair = [e12, e14, e24, e35, e36, e56];
            PairEven = [1, e12, e14, e24, e35, e36, e56,
                e1235, e1236, e1256, e1345, e1346, e1456, e2345, e2346, e2456];
        }
    }
}

ga::algebra! {
    /// G(1,3,0): spacetime.
    pub mod g13 {
        basis = [e0 = 1, e1 = -1, e2 = -1, e3 = -1];
        products = [geometric];
        types {
            Scalar = [1];
            Bivector = [e01, e02, e03, e23, e31, e12];
            Even = [1, e01, e02, e03, e23, e31, e12, e0123];
            #[versor] Boost = [1, e01];
            #[versor] Rotor = [1, e23, e31, e12];
        }
    }
}

ga::algebra! {
    /// G(3,0,1): projective (the null vector last).
    pub mod g301 {
        basis = (3, 0, 1);
        products = [geometric];
        types {
            Scalar = [1];
            Bivector = [e12, e13, e14, e23, e24, e34];
            Even = [1, e12, e13, e14, e23, e24, e34, e1234];
            #[versor] Translator = [1, e14, e24, e34];
            #[versor] Rotor = [1, e12, e13, e23];
        }
    }
}

ga::algebra! {
    /// G(1,1,1): one positive, one negative, one null vector.
    pub mod g111 {
        basis = [e1 = 1, e2 = -1, e3 = 0];
        products = [geometric];
        types {
            Scalar = [1];
            Bivector = [e12, e13, e23];
            Even = [1, e12, e13, e23];
            #[versor] Boost = [1, e12];
            #[versor] Null = [1, e13, e23];
        }
    }
}

ga::algebra! {
    /// G(4,0,0) and the conformal G(4,1,0) in its null basis: the existing cases.
    pub mod g4 {
        basis = (4, 0, 0);
        products = [geometric];
        types {
            Scalar = [1];
            Bivector = [e12, e13, e14, e23, e24, e34];
            Even = [1, e12, e13, e14, e23, e24, e34, e1234];
            /// `B β` leaves this type (`e13 e1234 ∝ e24`): no `exp`.
            Partial = [e12, e13, e34];
        }
    }
}

ga::algebra! {
    /// Conformal G(4,1,0), null basis.
    pub mod cga {
        orthonormal = [e1 = 1, e2 = 1, e3 = 1, e4 = 1, e5 = -1];
        basis = [eo = (e5 - e4) / 2, e1, e2, e3, ei = e4 + e5];
        products = [geometric];
        types {
            Scalar = [1];
            PointPair = [eo1, eo2, eo3, eoi, e12, e13, e23, e1i, e2i, e3i];
            Even = [1, eo1, eo2, eo3, eoi, e12, e13, e23, e1i, e2i, e3i, eo123, eo12i, eo13i, eo23i, e123i];
        }
    }
}

typed_impls!(g22; Scalar, Bivector, Even, Rotor, Boost, Lorentz, Sub3);
typed_impls!(g33; Scalar, Bivector, Split, SplitEven, Pair, PairEven);
typed_impls!(g13; Scalar, Bivector, Even, Boost, Rotor);
typed_impls!(g301; Scalar, Bivector, Even, Translator, Rotor);
typed_impls!(g111; Scalar, Bivector, Even, Boost, Null);
typed_impls!(g4; Scalar, Bivector, Even, Partial);
typed_impls!(cga; Scalar, PointPair, Even);

/// The dense exponential: `exp(b / 2ˢ)` by 30 Taylor terms, squared `s` times.
fn reference_exp<D: DenseMv<S = f64>>(b: &D) -> D {
    let norm: f64 = b.coeffs().iter().map(|c| c.abs()).sum();
    let mut s = 0;
    while norm / f64::from(1u32 << s) > 0.25 {
        s += 1;
    }
    let k = 1.0 / f64::from(1u32 << s);
    let small = D::from_slice(&b.coeffs().iter().map(|c| c * k).collect::<Vec<_>>());
    let mut e = taylor_exp(&small, 30);
    for _ in 0..s {
        e = e.prod(ga::Product::Geometric, &e);
    }
    e
}

/// `|got − want| ≤ tol · max(1, ‖want‖∞)` coefficient by coefficient.
fn assert_near<D: DenseMv<S = f64>>(got: &D, want: &D, tol: f64, what: &str) {
    let size = want.coeffs().iter().fold(1.0f64, |m, c| m.max(c.abs()));
    for (k, (g, w)) in got.coeffs().iter().zip(want.coeffs()).enumerate() {
        assert!(
            (g - w).abs() <= tol * size,
            "{what}: coefficient {k}: {g} vs {w}\n got  {got:?}\n want {want:?}"
        );
    }
}

/// `exp(b)` (typed) against the reference; returns whether `b`'s invariants are complex
/// (`δ > α²` for `B² = α + β`, `β² = δ`).
fn check_exp<D, B, E>(b: B, e: E, what: &str) -> bool
where
    D: DenseMv<S = f64>,
    B: Value<D>,
    E: Value<D>,
{
    let d = b.into_dense();
    assert_near(
        &e.into_dense(),
        &reference_exp(&d),
        1e-12,
        &format!("exp({what}) = exp({b:?})"),
    );
    let sq = d.prod(ga::Product::Geometric, &d);
    let alpha = sq.coeffs()[0];
    let beta = sq.grade_part(4);
    let delta = beta.prod(ga::Product::Geometric, &beta).coeffs()[0];
    delta > alpha * alpha
}

/// Random bivectors of type `B` at several magnitudes (the series and both closed forms
/// of `exp_bivector_coefficients`); returns (cases, complex cases).
fn sweep<D, B, E>(rng: &mut Rng, n: usize, what: &str, exp: impl Fn(B) -> E) -> (usize, usize)
where
    D: DenseMv<S = f64>,
    B: Typed<D>,
    E: Value<D>,
{
    let mut complex = 0;
    for i in 0..n {
        let r = [0.05, 0.5, 1.0, 2.0][i % 4];
        let c: Vec<f64> = rng.floats(B::LEN, r);
        let b = B::from_coeffs(&c);
        complex += usize::from(check_exp(b, exp(b), what));
    }
    (n, complex)
}

#[test]
fn split_signatures_complex_invariants() {
    let mut rng = Rng::new(0xe4a1);
    let (n, c) = sweep(&mut rng, 60, "G(2,2,0) bivector", g22::Bivector::exp);
    eprintln!("G(2,2,0): {n} bivectors, {c} with complex invariants");
    assert!(c >= 10 && c + 10 <= n, "both kinds of invariants sampled");
    let (n2, c2) = sweep(&mut rng, 40, "G(3,3,0) split bivector", g33::Split::exp);
    eprintln!("G(3,3,0) split: {n2} bivectors, {c2} with complex invariants");
    assert!(c2 >= 5, "complex invariants sampled");
    let (n3, _) = sweep(&mut rng, 40, "G(3,3,0) so(2,1) ⊕ so(1,2)", g33::Pair::exp);
    let (n4, _) = sweep(&mut rng, 20, "G(2,2,0) so(2,1)", g22::Sub3::exp);
    eprintln!("G(3,3,0) pair: {n3}, G(2,2,0) so(2,1): {n4}");

    // The kind of sample: `e12 + e34`-type rotation mixed with boosts so that
    // δ > α²; and a nearly repeated complex pair (δ = α² (1 + ε)).
    for b in [
        g22::Bivector::new(0.9, 0.3, -0.7, 0.4, 0.6, -0.2),
        g22::Bivector::new(1.0, 0.5, 0.0, 0.0, 0.5, 1.0),
        g22::Bivector::new(0.0, 1.2, 0.0, 0.0, 1.2, 0.3),
    ] {
        check_exp(b, b.exp(), "G(2,2,0) fixed");
    }
    let b = g22::Bivector::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    assert!(!check_exp(b, b.exp(), "G(2,2,0) e12 + e34 (repeated)"));
    for eps in [1e-3, 1e-8, 1e-12, 0.0, -1e-12, -1e-8] {
        // e12 + y e34 + z (e13 + e24): α = −1 − y² + 2z², δ = 4(y + z²)²; pick y, z on
        // the curve δ = α² (repeated invariants) and perturb.
        let z: f64 = 0.6;
        let y = 1.0 + eps;
        let b = g22::Bivector::new(1.0, z, 0.0, 0.0, z, y);
        check_exp(b, b.exp(), "G(2,2,0) near repeated");
    }
    // Null bivectors (B² = 0: e12 + e13) and perturbations of them; a simple boost.
    for b in [
        g22::Bivector::new(1.0, 1.0, 0.0, 0.0, 0.0, 0.0),
        g22::Bivector::new(1.0, 1.0, 0.0, 0.0, 0.0, 1e-9),
        g22::Bivector::new(1.0, 1.0 + 1e-9, 0.0, 0.0, 0.0, 0.0),
        g22::Bivector::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0),
    ] {
        check_exp(b, b.exp(), "G(2,2,0) null or simple");
    }
}

/// The general bivector of G(3,3,0) has no generated `exp` (three invariants), nor a
/// G(4,0,0) type that `B β` leaves: `exp()` resolves to the fallback trait's method
/// only where the inherent one does not exist.
#[test]
fn three_invariants_refuse_exp() {
    struct Refused;
    trait NoExp {
        fn exp(self) -> Refused;
    }
    impl<T> NoExp for T {
        fn exp(self) -> Refused {
            Refused
        }
    }
    let _: Refused = g33::Bivector::<f64>::zero().exp();
    // Two invariants, but `B β` is not a bivector of the type.
    let _: Refused = g4::Partial::<f64>::zero().exp();
    // The two-invariant types keep theirs.
    let _: g33::SplitEven = g33::Split::<f64>::zero().exp();
    let _: g33::PairEven = g33::Pair::<f64>::zero().exp();
}

#[test]
fn lorentzian_and_degenerate_signatures() {
    let mut rng = Rng::new(0xe4a2);
    let mut total = 0;
    for (n, c) in [
        sweep(&mut rng, 40, "G(1,3,0) bivector", g13::Bivector::exp),
        sweep(&mut rng, 40, "G(3,0,1) bivector", g301::Bivector::exp),
        sweep(&mut rng, 30, "G(1,1,1) bivector", g111::Bivector::exp),
        sweep(&mut rng, 30, "G(4,0,0) bivector", g4::Bivector::exp),
        sweep(&mut rng, 40, "G(4,1,0) point pair", cga::PointPair::exp),
    ] {
        assert_eq!(c, 0, "real invariants in these signatures");
        total += n;
    }
    eprintln!("Lorentzian, degenerate, Euclidean, conformal: {total} bivectors");
    // Null parts: pure translations and a screw along its axis in G(3,0,1); a null
    // bivector of G(1,1,1) and of spacetime; zero.
    for b in [
        g301::Bivector::new(0.0, 0.0, 1.0, 0.0, -2.0, 0.5),
        g301::Bivector::new(0.0, 0.0, 1.5, 0.8, 0.0, 0.0),
        g301::Bivector::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    ] {
        check_exp(b, b.exp(), "G(3,0,1) null part");
    }
    let b = g111::Bivector::new(0.0, 1.0, -2.0);
    check_exp(b, b.exp(), "G(1,1,1) null");
    let b = g13::Bivector::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    check_exp(b, b.exp(), "G(1,3,0) e01 + e12 (null)");
}

/// `log` where it is generated (scalar + bivectors with `B²` a scalar): `exp(log R) = R`
/// for normalised `R` in the domain (any rotation but the half turn; boosts and null
/// rotors with a positive scalar part), and `log(exp L) = L` for rotation angles below π.
#[test]
fn log_round_trips() {
    // `exp(log v) = v`, to 1e-12.
    macro_rules! exp_of_log {
        ($v:expr, $what:expr) => {{
            let v = $v;
            assert_near(&v.log().exp().to_dense(), &v.to_dense(), 1e-12, $what);
        }};
    }
    let mut rng = Rng::new(0xe4a3);
    let mut n = 0;
    for _ in 0..20 {
        let t = rng.float(-3.0, 3.0);
        exp_of_log!(g22::Rotor::new(t.cos(), t.sin()), "G(2,2,0) rotor");
        exp_of_log!(g22::Boost::new(t.cosh(), t.sinh()), "G(2,2,0) boost");
        exp_of_log!(g13::Boost::new(t.cosh(), t.sinh()), "G(1,3,0) boost");
        exp_of_log!(g111::Boost::new(t.cosh(), t.sinh()), "G(1,1,1) boost");
        // Mixed: exp of a random so(2,1) bivector (B² of either sign).
        let b = g22::Sub3::from_array(rng.floats(3, 1.0).try_into().unwrap());
        // (|B| ≤ √3 < π: log is the inverse of exp.)
        let r: g22::Lorentz = b.exp();
        assert_near(
            &r.log().to_dense(),
            &b.to_dense(),
            1e-12,
            "G(2,2,0) log(exp B)",
        );
        assert_near(
            &r.log().exp().to_dense(),
            &r.to_dense(),
            1e-12,
            "G(2,2,0) so(2,1)",
        );
        // Null: translators of G(3,0,1) and G(1,1,1).
        let tr = g301::Translator::new(
            1.0,
            rng.float(-2.0, 2.0),
            rng.float(-2.0, 2.0),
            rng.float(-2.0, 2.0),
        );
        assert_near(
            &tr.log().exp().to_dense(),
            &tr.to_dense(),
            1e-12,
            "G(3,0,1) translator",
        );
        let nu = g111::Null::new(1.0, rng.float(-2.0, 2.0), rng.float(-2.0, 2.0));
        assert_near(
            &nu.log().exp().to_dense(),
            &nu.to_dense(),
            1e-12,
            "G(1,1,1) null rotor",
        );
        let r = g13::Rotor::from_array(rng.floats(4, 1.0).try_into().unwrap())
            .normalized()
            .unwrap();
        assert_near(
            &r.log().exp().to_dense(),
            &r.to_dense(),
            1e-12,
            "G(1,3,0) rotor",
        );
        let r = g301::Rotor::from_array(rng.floats(4, 1.0).try_into().unwrap())
            .normalized()
            .unwrap();
        assert_near(
            &r.log().exp().to_dense(),
            &r.to_dense(),
            1e-12,
            "G(3,0,1) rotor",
        );
        n += 10;
    }
    eprintln!("log round trips: {n}");
}
