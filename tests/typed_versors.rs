//! Versors: `a >> b` (closed-form apply) and `ga::Sandwich` against the dense
//! `a b ã`, inverses, and `exp` / `log` against the dense Taylor series, including
//! the near-degenerate inputs the closed forms special-case.

#[macro_use]
mod typed_common;

use ga::{Apply, Geometric};
use std::ops::Shr;
use typed_common::*;

ga::algebra! {
    /// Euclidean 3D.
    pub mod g3 {
        basis = (3, 0, 0);
        types {
            Scalar = [1];
            Vector = [e1, e2, e3];
            Bivector = [e23, e31, e12];
            Trivector = [e123];
            #[versor] Rotor = [1, e23, e31, e12];
            #[versor] Odd = [e1, e2, e3, e123];
        }
    }
}

ga::algebra! {
    /// Projective 3D, e0 first.
    pub mod pga {
        basis = [e0 = 0, e1 = 1, e2 = 1, e3 = 1];
        types {
            Scalar = [1];
            Vector = [e0, e1, e2, e3];
            Ideal = [e01, e02, e03];
            Bivector = [e01, e02, e03, e12, e31, e23];
            Trivector = [e021, e013, e032, e123];
            Pseudoscalar = [e0123];
            #[versor] Translator = [1, e01, e02, e03];
            #[versor] Motor = [1, e01, e02, e03, e12, e31, e23, e0123];
            #[versor] OddVersor = [e0, e1, e2, e3, e021, e013, e032, e123];
        }
    }
}

ga::algebra! {
    /// Conformal GA in the null basis.
    pub mod cga {
        orthonormal = [e1 = 1, e2 = 1, e3 = 1, e4 = 1, e5 = -1];
        basis = [eo = (e5 - e4) / 2, e1, e2, e3, ei = e4 + e5];
        types {
            Scalar = [1];
            Euclid = [e1, e2, e3];
            Point = [eo, e1, e2, e3, ei];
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

ga::algebra! {
    /// Euclidean 4D: bivectors are not simple in general (e12 + e34).
    pub mod g4 {
        basis = (4, 0, 0);
        types {
            Scalar = [1];
            Vector = [e1, e2, e3, e4];
            Bivector = [e12, e13, e14, e23, e24, e34];
            #[versor] Even = [1, e12, e13, e14, e23, e24, e34, e1234];
        }
    }
}

ga::algebra! {
    /// The plane, with the bivector declared as `e21`.
    pub mod g2 {
        basis = (2, 0, 0);
        types {
            Scalar = [1];
            Vector = [e1, e2];
            Bivector = [e21];
            #[versor] Rotor = [1, e12];
        }
    }
}

ga::algebra! {
    /// The quaternions, G(0,2,0).
    pub mod quat {
        basis = (0, 2, 0);
        types {
            Scalar = [1];
            Vector = [e1, e2];
            Bivector = [e12];
            #[versor] Even = [1, e12];
        }
    }
}

ga::algebra! {
    /// Spacetime G(1,3,0): boosts are hyperbolic.
    pub mod sta {
        basis = (1, 3, 0);
        types {
            Scalar = [1];
            Vector = [e1, e2, e3, e4];
            Bivector = [e12, e13, e14, e23, e24, e34];
            #[versor] Even = [1, e12, e13, e14, e23, e24, e34, e1234];
            #[versor] Boost = [1, e12];
        }
    }
}

typed_impls!(g3; Scalar, Vector, Bivector, Trivector, Rotor, Odd);
typed_impls!(pga; Scalar, Vector, Ideal, Bivector, Trivector, Pseudoscalar, Translator, Motor, OddVersor);
typed_impls!(cga; Scalar, Euclid, Point, DualPlane, FlatPoint, Line, PointPair, Circle, Sphere,
    Pseudoscalar, Rotor, Translator, Motor, EvenVersor, OddVersor);
typed_impls!(g4; Scalar, Vector, Bivector, Even);
typed_impls!(g2; Scalar, Vector, Bivector, Rotor);
typed_impls!(quat; Scalar, Vector, Bivector, Even);
typed_impls!(sta; Scalar, Vector, Bivector, Even, Boost);
versor_impls!(g3; Rotor, Odd);
versor_impls!(pga; Translator, Motor, OddVersor);
versor_impls!(cga; Rotor, Translator, Motor, EvenVersor, OddVersor);
versor_impls!(g4; Even);
versor_impls!(g2; Rotor);
versor_impls!(quat; Even);
versor_impls!(sta; Even, Boost);
sandwich_impls!(g3; [Rotor, Odd]; [Scalar, Vector, Bivector, Trivector, Rotor, Odd]);
sandwich_impls!(pga; [Translator, Motor, OddVersor];
    [Scalar, Vector, Ideal, Bivector, Trivector, Pseudoscalar, Translator, Motor, OddVersor]);
sandwich_impls!(cga; [Rotor, Translator, Motor, EvenVersor, OddVersor];
    [Scalar, Euclid, Point, DualPlane, FlatPoint, Line, PointPair, Circle, Sphere,
     Pseudoscalar, Rotor, Translator, Motor, EvenVersor, OddVersor]);
sandwich_impls!(g4; [Even]; [Scalar, Vector, Bivector, Even]);
sandwich_impls!(g2; [Rotor]; [Scalar, Vector, Bivector, Rotor]);
sandwich_impls!(quat; [Even]; [Scalar, Vector, Bivector, Even]);
sandwich_impls!(sta; [Even, Boost]; [Scalar, Vector, Bivector, Even, Boost]);

// ---------------------------------------------------------------------------------
// Generic checks
// ---------------------------------------------------------------------------------

/// `v >> x`, `v.apply(x)` and `v.sandwich(x)` against the dense `v x ṽ`, for each
/// versor `v` of `versors` and random integer `x`: exactly (`tol = None`, for
/// integer versors) or within `tol`. The type `X` must be closed under the versors
/// (asserted). Returns the number of comparisons.
fn check_apply<D, V, X>(versors: &[V], rng: &mut Rng, samples: usize, tol: Option<f64>) -> usize
where
    D: DenseMv<S = f64>,
    V: Typed<D> + Apply<X> + Shr<X, Output = X> + FullSandwich<X, D>,
    X: Typed<D>,
{
    // Only the typed calls are generic over the pair (compile time).
    let run = |vi: usize, cx: &[f64]| -> [D; 5] {
        let (v, x) = (versors[vi], X::from_coeffs(cx));
        [
            v.into_dense(),
            x.into_dense(),
            (v >> x).into_dense(),
            v.apply(x).into_dense(),
            v.full_sandwich(x),
        ]
    };
    let what = format!("{} >> {}", V::type_name(), X::type_name());
    compare_apply(
        versors.len(),
        (X::LEN, &X::masks()),
        rng,
        samples,
        tol,
        &what,
        &run,
    )
}

/// The body of [`check_apply`], generic over the algebra only.
fn compare_apply<D: DenseMv<S = f64>>(
    versors: usize,
    (len, masks): (usize, &[usize]),
    rng: &mut Rng,
    samples: usize,
    tol: Option<f64>,
    what: &str,
    run: &dyn Fn(usize, &[f64]) -> [D; 5],
) -> usize {
    let mut checks = 0;
    for vi in 0..versors {
        for _ in 0..samples {
            let [v, x, by_op, by_apply, full] = run(vi, &rng.ints::<f64>(len, 4));
            let want = v.sandwich_with(&x);
            assert!(
                want.coeffs()
                    .iter()
                    .enumerate()
                    .all(|(k, c)| masks.contains(&k) || c.abs() <= tol.unwrap_or(0.0) * 100.0),
                "{what}: the type is not closed under the versor: {want:?}"
            );
            match tol {
                None => {
                    assert_eq!(by_op, want, "{what}\n v = {v:?}\n x = {x:?}");
                    assert_eq!(full, want, "{what} (sandwich)");
                }
                Some(t) => {
                    assert_close(&by_op, &want, t, what);
                    assert_close(&full, &want, t, what);
                }
            }
            assert_eq!(by_op, by_apply, "{what}: `>>` is `apply`");
            checks += 3;
        }
    }
    checks
}

/// Runs [`check_apply`] for each listed rhs type.
macro_rules! apply_all {
    ($m:ident, $versors:expr, $rng:expr, $samples:expr, $tol:expr; $($x:ident),+ $(,)?) => {{
        let mut n = 0usize;
        $( n += check_apply::<$m::Dense, _, $m::$x>($versors, $rng, $samples, $tol); )+
        n
    }};
}

/// The full sandwich equals the dense `a b ã` exactly for any integer `a` (a versor
/// or not).
fn check_sandwich<D, V, X>(rng: &mut Rng, samples: usize) -> usize
where
    D: DenseMv<S = f64>,
    V: Typed<D> + FullSandwich<X, D>,
    X: Typed<D>,
{
    for _ in 0..samples {
        let a = V::random(rng, 3);
        let x = X::random(rng, 3);
        let want = a.into_dense().sandwich_with(&x.into_dense());
        let got = a.full_sandwich(x);
        assert_eq!(got, want, "{} sandwich {}", V::type_name(), X::type_name());
    }
    samples
}

/// `v * v.inverse() == 1` within `tol`, and the inverse equals the dense `ṽ / (v ṽ)`.
fn check_inverse<D, V>(versors: &[V], tol: f64) -> usize
where
    D: DenseMv<S = f64>,
    V: Versor<D> + Geometric<V>,
    <V as Geometric<V>>::Output: Value<D>,
{
    let mut one = vec![0.0; D::size()];
    one[0] = 1.0;
    let one = D::from_slice(&one);
    let mut n = 0;
    for &v in versors {
        let d = v.into_dense();
        let r = d.un(ga::Unary::Reverse);
        let vv = d.prod(ga::Product::Geometric, &r).coeffs()[0];
        if vv.abs() < 1e-6 {
            assert!(
                vv != 0.0 || v.inverse_of().is_none(),
                "null versor has no inverse"
            );
            continue;
        }
        let inv = v.inverse_of().expect("an invertible versor");
        let want: Vec<f64> = r.coeffs().iter().map(|c| c / vv).collect();
        assert_close(&inv.into_dense(), &D::from_slice(&want), tol, "inverse");
        let p = v.geometric(inv).into_dense();
        assert_close(&p, &one, tol, &format!("{} * inverse", V::type_name()));
        n += 2;
    }
    n
}

fn vectors<D: DenseMv<S = f64>, V: Typed<D>>(rng: &mut Rng, n: usize) -> Vec<V> {
    (0..n).map(|_| V::random(rng, 3)).collect()
}

// ---------------------------------------------------------------------------------
// Apply and sandwich
// ---------------------------------------------------------------------------------

#[test]
fn g3_apply() {
    use g3::*;
    let mut rng = Rng::new(0x3001);
    let vs: Vec<Vector> = vectors(&mut rng, 24);
    let rotors: Vec<Rotor> = vs.chunks(2).map(|p| p[0] * p[1]).collect();
    let odd: Vec<Odd> = vs
        .chunks(3)
        .map(|p| p[0] * p[1] * p[2])
        .chain(vs.iter().take(4).map(|&v| Odd::from(v)))
        .collect();
    let mut n =
        apply_all!(g3, &rotors, &mut rng, 4, None; Scalar, Vector, Bivector, Trivector, Rotor, Odd);
    n += apply_all!(g3, &odd, &mut rng, 4, None; Scalar, Vector, Bivector, Trivector, Rotor, Odd);
    // Normalised rotors from exp: the motion `R x R̃` (tolerance).
    let exps: Vec<Rotor> = (0..8)
        .map(|_| Bivector::from_array(rng.floats(3, 2.0).try_into().unwrap()).exp())
        .collect();
    n += apply_all!(g3, &exps, &mut rng, 4, Some(1e-12); Vector, Bivector, Rotor);
    n += check_inverse(&rotors, 1e-12) + check_inverse(&odd, 1e-12) + check_inverse(&exps, 1e-12);
    n += for_pairs!(check_sandwich, g3, f64, (&mut rng, 8); [Rotor, Odd];
        [Scalar, Vector, Bivector, Trivector, Rotor, Odd]);
    eprintln!("G(3,0,0) versors: {n} checks");
}

#[test]
fn pga_apply() {
    use pga::*;
    let mut rng = Rng::new(0x3011);
    let planes: Vec<Vector> = vectors(&mut rng, 40);
    let motors: Vec<Motor> = planes
        .chunks(2)
        .take(6)
        .map(|p| p[0] * p[1])
        .chain(planes[12..].chunks(4).map(|p| p[0] * p[1] * p[2] * p[3]))
        .collect();
    let translators: Vec<Translator> = (0..6)
        .map(|_| {
            Translator::new(
                1.0,
                rng.int(-3, 3) as f64,
                rng.int(-3, 3) as f64,
                rng.int(-3, 3) as f64,
            )
        })
        .collect();
    let odd: Vec<OddVersor> = planes
        .chunks(3)
        .take(6)
        .map(|p| p[0] * p[1] * p[2])
        .chain(planes.iter().take(4).map(|&p| OddVersor::from(p)))
        .collect();
    let mut n = apply_all!(pga, &motors, &mut rng, 3, None;
        Scalar, Vector, Ideal, Bivector, Trivector, Pseudoscalar, Translator, Motor, OddVersor);
    n += apply_all!(pga, &translators, &mut rng, 3, None;
        Scalar, Vector, Ideal, Bivector, Trivector, Pseudoscalar, Translator, Motor, OddVersor);
    n += apply_all!(pga, &odd, &mut rng, 3, None;
        Scalar, Vector, Ideal, Bivector, Trivector, Pseudoscalar, Translator, Motor, OddVersor);
    // Motors as exponentials of random bivectors (screws), and translators as
    // exponentials of ideal lines.
    let screws: Vec<Motor> = (0..8)
        .map(|_| Bivector::from_array(rng.floats(6, 1.5).try_into().unwrap()).exp())
        .collect();
    let shifts: Vec<Translator> = (0..4)
        .map(|_| Ideal::from_array(rng.floats(3, 2.0).try_into().unwrap()).exp())
        .collect();
    n += apply_all!(pga, &screws, &mut rng, 3, Some(1e-11);
        Vector, Bivector, Trivector, Motor);
    n += apply_all!(pga, &shifts, &mut rng, 3, Some(1e-12); Vector, Bivector, Trivector);
    n += check_inverse(&motors, 1e-12)
        + check_inverse(&translators, 1e-12)
        + check_inverse(&odd, 1e-12)
        + check_inverse(&screws, 1e-12);
    n += for_pairs!(check_sandwich, pga, f64, (&mut rng, 6);
        [Translator, Motor, OddVersor];
        [Scalar, Vector, Ideal, Bivector, Trivector, Pseudoscalar, Translator, Motor, OddVersor]);
    eprintln!("PGA versors: {n} checks");
}

#[test]
fn cga_apply() {
    use cga::*;
    let mut rng = Rng::new(0x3021);
    let e: Vec<Euclid> = vectors(&mut rng, 12);
    let rotors: Vec<Rotor> = e.chunks(2).map(|p| p[0] * p[1]).collect();
    let translators: Vec<Translator> = (0..6)
        .map(|_| {
            Translator::new(
                1.0,
                rng.int(-3, 3) as f64,
                rng.int(-3, 3) as f64,
                rng.int(-3, 3) as f64,
            )
        })
        .collect();
    let planes: Vec<DualPlane> = vectors(&mut rng, 24);
    let motors: Vec<Motor> = planes
        .chunks(2)
        .take(4)
        .map(|p| p[0] * p[1])
        .chain(planes[8..].chunks(4).map(|p| (p[0] * p[1]) * (p[2] * p[3])))
        .collect();
    let spheres: Vec<Point> = vectors(&mut rng, 24);
    let even: Vec<EvenVersor> = spheres
        .chunks(2)
        .take(4)
        .map(|p| p[0] * p[1])
        .chain(
            spheres[8..]
                .chunks(4)
                .map(|p| (p[0] * p[1]) * (p[2] * p[3])),
        )
        .collect();
    let odd: Vec<OddVersor> = spheres
        .chunks(3)
        .take(4)
        .map(|p| p[0] * p[1] * p[2])
        .chain(spheres.iter().take(4).map(|&p| OddVersor::from(p)))
        .collect();
    let mut n = 0;
    for motion in [
        rotors.iter().map(|&r| Motor::from(r)).collect::<Vec<_>>(),
        translators
            .iter()
            .map(|&t| Motor::from(t))
            .collect::<Vec<_>>(),
        motors.clone(),
    ] {
        n += apply_all!(cga, &motion, &mut rng, 2, None;
            Scalar, Point, DualPlane, FlatPoint, Line, PointPair, Circle, Sphere, Pseudoscalar, Motor);
    }
    n += apply_all!(cga, &rotors, &mut rng, 2, None; Euclid, Point, Line, Rotor);
    n += apply_all!(cga, &translators, &mut rng, 2, None; Point, DualPlane, FlatPoint, Line, Translator);
    n += apply_all!(cga, &even, &mut rng, 2, None;
        Scalar, Point, PointPair, Circle, Sphere, Pseudoscalar, EvenVersor, OddVersor);
    n += apply_all!(cga, &odd, &mut rng, 2, None;
        Scalar, Point, PointPair, Circle, Sphere, Pseudoscalar, EvenVersor, OddVersor);
    // Screws as exponentials of lines.
    let screws: Vec<Motor> = (0..6)
        .map(|_| Line::from_array(rng.floats(6, 1.5).try_into().unwrap()).exp())
        .collect();
    n += apply_all!(cga, &screws, &mut rng, 3, Some(1e-11); Point, Line, Circle, Sphere);
    n += check_inverse(&rotors, 1e-12)
        + check_inverse(&translators, 1e-12)
        + check_inverse(&motors, 1e-12)
        + check_inverse(&even, 1e-12)
        + check_inverse(&odd, 1e-12)
        + check_inverse(&screws, 1e-12);
    n += for_pairs!(check_sandwich, cga, f64, (&mut rng, 3);
        [Rotor, Translator, Motor, EvenVersor, OddVersor];
        [Scalar, Euclid, Point, DualPlane, FlatPoint, Line, PointPair, Circle, Sphere,
         Pseudoscalar, Rotor, Translator, Motor, EvenVersor, OddVersor]);
    eprintln!("CGA null basis versors: {n} checks");
}

#[test]
fn small_algebras_apply() {
    let mut rng = Rng::new(0x3031);
    let mut n = 0;
    {
        use g4::*;
        let vs: Vec<Vector> = vectors(&mut rng, 24);
        let even: Vec<Even> = vs
            .chunks(2)
            .take(4)
            .map(|p| p[0] * p[1])
            .chain(vs[8..].chunks(4).map(|p| (p[0] * p[1]) * (p[2] * p[3])))
            .collect();
        n += apply_all!(g4, &even, &mut rng, 3, None; Scalar, Vector, Bivector, Even);
        n += check_inverse(&even, 1e-12);
        n += for_pairs!(check_sandwich, g4, f64, (&mut rng, 6); [Even];
            [Scalar, Vector, Bivector, Even]);
    }
    {
        use g2::*;
        let vs: Vec<Vector> = vectors(&mut rng, 12);
        let rotors: Vec<Rotor> = vs.chunks(2).map(|p| p[0] * p[1]).collect();
        n += apply_all!(g2, &rotors, &mut rng, 3, None; Scalar, Vector, Bivector, Rotor);
        n += check_inverse(&rotors, 1e-12);
        n += for_pairs!(check_sandwich, g2, f64, (&mut rng, 6); [Rotor];
            [Scalar, Vector, Bivector, Rotor]);
    }
    {
        use quat::*;
        let vs: Vec<Vector> = vectors(&mut rng, 12);
        let rotors: Vec<Even> = vs.chunks(2).map(|p| p[0] * p[1]).collect();
        n += apply_all!(quat, &rotors, &mut rng, 3, None; Scalar, Vector, Bivector, Even);
        n += check_inverse(&rotors, 1e-12);
        n += for_pairs!(check_sandwich, quat, f64, (&mut rng, 6); [Even];
            [Scalar, Vector, Bivector, Even]);
    }
    {
        use sta::*;
        let vs: Vec<Vector> = vectors(&mut rng, 24);
        let even: Vec<Even> = vs
            .chunks(2)
            .take(4)
            .map(|p| p[0] * p[1])
            .chain(vs[8..].chunks(4).map(|p| (p[0] * p[1]) * (p[2] * p[3])))
            .collect();
        n += apply_all!(sta, &even, &mut rng, 3, None; Scalar, Vector, Bivector, Even);
        let boosts: Vec<Boost> = (0..4)
            .map(|_| {
                let phi = rng.float(-2.0, 2.0);
                Boost::new(phi.cosh(), phi.sinh())
            })
            .collect();
        n += apply_all!(sta, &boosts, &mut rng, 3, Some(1e-12); Vector, Bivector, Even);
        n += check_inverse(&even, 1e-12) + check_inverse(&boosts, 1e-12);
        n += for_pairs!(check_sandwich, sta, f64, (&mut rng, 6); [Even, Boost];
            [Scalar, Vector, Bivector, Even, Boost]);
    }
    eprintln!("G(4,0,0), G(2,0,0), G(0,2,0), G(1,3,0) versors: {n} checks");
}

/// The spec's pinned examples, in the null-basis CGA: the rotor about e3 by π/2 maps
/// up(e1) to up(e2); a translator maps up(x) to up(x + t); a motor about a line
/// leaves the line's points fixed.
#[test]
fn cga_conventions() {
    use cga::*;
    let up = |x: [f64; 3]| {
        let h = 0.5 * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        Point::new(1.0, x[0], x[1], x[2], h)
    };
    let close = |a: Point, b: Point| {
        assert_close(&a.to_dense(), &b.to_dense(), 1e-12, "point");
    };
    let th = std::f64::consts::FRAC_PI_2;
    let r = Rotor::new((th / 2.0).cos(), -(th / 2.0).sin(), 0.0, 0.0);
    close(r >> up([1.0, 0.0, 0.0]), up([0.0, 1.0, 0.0]));
    let t = [1.0, -2.0, 0.5];
    let tr = Translator::new(1.0, -0.5 * t[0], -0.5 * t[1], -0.5 * t[2]);
    let x = [0.3, 0.4, -1.0];
    close(tr >> up(x), up([x[0] + t[0], x[1] + t[1], x[2] + t[2]]));
    // The line through a = (1, 2, 0) along n = e3: L = B + ei (a ⌋ B) with B = n Ie = e12.
    let b = Line::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let a = Euclid::new(1.0, 2.0, 0.0);
    let ei = DualPlane::new(0.0, 0.0, 0.0, 1.0);
    let l_dense = b.to_dense()
        + ei.to_dense()
            * a.to_dense()
                .product(ga::Product::LeftContraction, &b.to_dense());
    let l = Line::from_dense(l_dense);
    assert_eq!(l.to_dense(), l_dense, "L is a line");
    assert_eq!(l, Line::new(1.0, 0.0, 0.0, 2.0, -1.0, 0.0));
    let m = l.scale(-0.7 / 2.0).exp();
    for z in [-1.0, 0.0, 2.5] {
        close(m >> up([1.0, 2.0, z]), up([1.0, 2.0, z]));
    }
}

// ---------------------------------------------------------------------------------
// exp and log
// ---------------------------------------------------------------------------------

/// `e` (a typed `exp(b)`) equals the 40-term Taylor series of the dense exp.
fn check_exp<D, B, E>(b: B, e: E, what: &str)
where
    D: DenseMv<S = f64>,
    B: Value<D>,
    E: Value<D>,
{
    let want = taylor_exp(&b.into_dense(), 40);
    assert_close(
        &e.into_dense(),
        &want,
        1e-12,
        &format!("exp({what}) = exp({b:?})"),
    );
}

#[test]
fn exp_matches_taylor() {
    let mut rng = Rng::new(0x3041);
    let mut n = 0;
    for _ in 0..20 {
        let b = g3::Bivector::from_array(rng.floats(3, 2.0).try_into().unwrap());
        check_exp(b, b.exp(), "G3 bivector");
        let b = pga::Bivector::from_array(rng.floats(6, 1.5).try_into().unwrap());
        check_exp(b, b.exp(), "PGA bivector");
        let b = pga::Ideal::from_array(rng.floats(3, 2.0).try_into().unwrap());
        check_exp(b, b.exp(), "PGA ideal line");
        let b = cga::Line::from_array(rng.floats(6, 1.5).try_into().unwrap());
        check_exp(b, b.exp(), "CGA line");
        let b = cga::PointPair::from_array(rng.floats(10, 1.0).try_into().unwrap());
        check_exp(b, b.exp(), "CGA point pair");
        let b = g4::Bivector::from_array(rng.floats(6, 1.5).try_into().unwrap());
        check_exp(b, b.exp(), "G4 bivector");
        let b = sta::Bivector::from_array(rng.floats(6, 1.0).try_into().unwrap());
        check_exp(b, b.exp(), "STA bivector");
        let b = g2::Bivector::new(rng.float(-3.0, 3.0));
        check_exp(b, b.exp(), "G2 bivector");
        let b = quat::Bivector::new(rng.float(-3.0, 3.0));
        check_exp(b, b.exp(), "quaternion bivector");
        n += 9;
    }
    eprintln!("exp vs Taylor: {n} random cases");
}

#[test]
fn exp_near_degenerate() {
    // Tiny bivectors, in every algebra with a closed form.
    for s in [1e-3, 1e-6, 1e-9, 1e-14, 0.0] {
        let b = g3::Bivector::new(s, -2.0 * s, 0.5 * s);
        check_exp(b, b.exp(), "tiny G3");
        let b = pga::Bivector::new(s, 2.0 * s, -s, 0.3 * s, s, -0.7 * s);
        check_exp(b, b.exp(), "tiny PGA");
        let b = cga::Line::new(s, -s, 0.5 * s, 2.0 * s, s, -s);
        check_exp(b, b.exp(), "tiny CGA line");
        let b = cga::PointPair::new(s, 0.2 * s, -s, 0.5 * s, s, -s, 0.5 * s, 2.0 * s, s, -s);
        check_exp(b, b.exp(), "tiny CGA point pair");
        let b = g4::Bivector::new(s, 0.5 * s, -s, 0.25 * s, 2.0 * s, s);
        check_exp(b, b.exp(), "tiny G4");
        let b = sta::Bivector::new(s, 0.5 * s, -s, 0.25 * s, 2.0 * s, s);
        check_exp(b, b.exp(), "tiny STA");
    }
    // Pure translations: null bivectors.
    let b = pga::Bivector::new(1.0, -2.0, 0.5, 0.0, 0.0, 0.0);
    check_exp(b, b.exp(), "PGA pure translation");
    let b = cga::Line::new(0.0, 0.0, 0.0, 1.0, -2.0, 0.5);
    check_exp(b, b.exp(), "CGA pure translation");
    // ... and almost pure ones.
    let b = pga::Bivector::new(1.0, -2.0, 0.5, 1e-9, 0.0, -1e-9);
    check_exp(b, b.exp(), "PGA near translation");
    let b = cga::Line::new(1e-9, 0.0, -1e-9, 1.0, -2.0, 0.5);
    check_exp(b, b.exp(), "CGA near translation");
    // CGA point pairs: the outer product of two points (B² > 0, a boost-like
    // transversion), a pure transversion eo ∧ t (null), and an imaginary point pair.
    let up = |x: [f64; 3]| {
        let h = 0.5 * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        cga::Point::new(1.0, x[0], x[1], x[2], h)
    };
    let pp: cga::PointPair = up([0.3, 0.1, -0.2]) ^ up([-0.1, 0.4, 0.2]);
    check_exp(pp, pp.exp(), "CGA real point pair");
    let b = cga::PointPair::new(0.5, -0.3, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    check_exp(b, b.exp(), "CGA transversion");
    let b = cga::PointPair::new(0.0, 0.0, 0.0, 0.7, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    check_exp(b, b.exp(), "CGA dilation eo ∧ ei");
    // A pure rotation in PGA and CGA (simple, through the origin), and a screw whose
    // translation is along its axis (e12 with e03 / e3i).
    let b = pga::Bivector::new(0.0, 0.0, 0.0, 0.4, -0.2, 0.9);
    check_exp(b, b.exp(), "PGA rotation");
    let b = pga::Bivector::new(0.0, 0.0, 1.5, 0.8, 0.0, 0.0);
    check_exp(b, b.exp(), "PGA screw along the axis");
    let b = cga::Line::new(0.8, 0.0, 0.0, 0.0, 0.0, 1.5);
    check_exp(b, b.exp(), "CGA screw along the axis");
    // Isoclinic bivectors of G(4,0,0): equal invariants.
    for (x, y) in [
        (1.0, 1.0),
        (1.0, -1.0),
        (0.7, 0.7),
        (2.0, 2.0),
        (1.0, 1.0 + 1e-7),
        (1.0, 1.0 + 1e-6),
        (1.0, 1.0 + 1e-4),
    ] {
        let b = g4::Bivector::new(x, 0.0, 0.0, 0.0, 0.0, y);
        check_exp(b, b.exp(), "G4 e12 + e34");
        // The same rotated: a general-looking isoclinic bivector e13 − e24 + e14 + e23.
        let b = g4::Bivector::new(0.0, x, x, y, -y, 0.0);
        check_exp(b, b.exp(), "G4 rotated isoclinic");
    }
    // Simple bivectors of G(4,0,0) (one invariant zero).
    let b = g4::Bivector::new(0.0, 1.2, 0.0, 0.0, 0.0, 0.0);
    check_exp(b, b.exp(), "G4 simple");
    // Spacetime: a pure boost, a pure rotation and a null bivector (B² = 0).
    let b = sta::Bivector::new(1.3, 0.0, 0.0, 0.0, 0.0, 0.0);
    check_exp(b, b.exp(), "STA boost");
    let b = sta::Bivector::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.3);
    check_exp(b, b.exp(), "STA rotation");
    let b = sta::Bivector::new(1.0, 0.0, 0.0, 1.0, 0.0, 0.0);
    assert_eq!(
        (b.to_dense() * b.to_dense()).coeffs,
        [0.0; 16],
        "e12 + e23 is null"
    );
    check_exp(b, b.exp(), "STA null");
}

#[test]
fn exp_of_log() {
    let mut rng = Rng::new(0x3051);
    let mut n = 0;
    for _ in 0..50 {
        // G(3,0,0): normalised rotors from two random vectors, including angles
        // beyond π/2 (negative scalar part).
        let a = g3::Vector::from_array(rng.floats(3, 1.0).try_into().unwrap());
        let b = g3::Vector::from_array(rng.floats(3, 1.0).try_into().unwrap());
        let r: g3::Rotor = (a * b).normalized().unwrap();
        let back = r.log().exp();
        assert_close(&back.to_dense(), &r.to_dense(), 1e-12, "G3 exp(log R)");
        // The plane, with a reversed bivector name, and the quaternions.
        let t = rng.float(-3.1, 3.1);
        let r = g2::Rotor::new(t.cos(), t.sin());
        assert_close(
            &r.log().exp().to_dense(),
            &r.to_dense(),
            1e-12,
            "G2 exp(log R)",
        );
        let r = quat::Even::new(t.cos(), t.sin());
        assert_close(
            &r.log().exp().to_dense(),
            &r.to_dense(),
            1e-12,
            "quat exp(log R)",
        );
        // Spacetime boosts (hyperbolic).
        let phi = rng.float(-2.0, 2.0);
        let k = sta::Boost::new(phi.cosh(), phi.sinh());
        assert_close(
            &k.log().exp().to_dense(),
            &k.to_dense(),
            1e-12,
            "STA exp(log boost)",
        );
        // PGA and CGA translators (nilpotent).
        let tr = pga::Translator::new(
            1.0,
            rng.float(-2.0, 2.0),
            rng.float(-2.0, 2.0),
            rng.float(-2.0, 2.0),
        );
        assert_close(
            &tr.log().exp().to_dense(),
            &tr.to_dense(),
            1e-12,
            "PGA exp(log T)",
        );
        let tr = cga::Translator::new(
            1.0,
            rng.float(-2.0, 2.0),
            rng.float(-2.0, 2.0),
            rng.float(-2.0, 2.0),
        );
        assert_close(
            &tr.log().exp().to_dense(),
            &tr.to_dense(),
            1e-12,
            "CGA exp(log T)",
        );
        let r: cga::Rotor = (cga::Euclid::from_array(rng.floats(3, 1.0).try_into().unwrap())
            * cga::Euclid::from_array(rng.floats(3, 1.0).try_into().unwrap()))
        .normalized()
        .unwrap();
        assert_close(
            &r.log().exp().to_dense(),
            &r.to_dense(),
            1e-12,
            "CGA exp(log R)",
        );
        n += 7;
    }
    // Near the identity and at the identity.
    for s in [1e-4, 1e-8, 1e-12, 0.0] {
        let r = g3::Rotor::new(1.0, s, -s, 0.5 * s).normalized().unwrap();
        assert_close(&r.log().exp().to_dense(), &r.to_dense(), 1e-14, "G3 near 1");
        n += 1;
    }
    // Near a half turn (scalar part close to −1).
    let r = g3::Rotor::new(-1.0, 1e-7, 0.0, 0.0).normalized().unwrap();
    assert_close(
        &r.log().exp().to_dense(),
        &r.to_dense(),
        1e-12,
        "G3 near half turn",
    );
    eprintln!("exp(log R): {} cases", n + 1);
}

/// Regression test of a bug found here (fixed with divided differences) in the
/// invariant-decomposition `exp`:
/// when the two invariants are close but not equal (`disc ≤ √ε · scale`), `exp`
/// switches to the equal-invariants formula, whose error is first order in their
/// difference: `exp(e12 + (1 + δ) e34)` is off by ≈ 0.27 δ (2.7e-10 at δ = 1e-9,
/// 1.5e-9 at δ = 1e-8 for rotated copies), while the general branch is exact to
/// rounding down to δ = 1e-7 at least. Suggested fix: take the fallback only when
/// `disc` is at rounding level (`disc > ε · scale`, not `√ε · scale`), or evaluate the
/// divided differences `(s₁c₂λ₁ − c₁s₂λ₂)/(λ₁ − λ₂)` and `(s₁c₂ − c₁s₂)/(λ₁ − λ₂)`
/// (the coefficients of `B` and `Bβ/2`) with a series when `λ₁ ≈ λ₂`.
#[test]
fn exp_nearly_isoclinic() {
    let mut rng = Rng::new(0x3061);
    for d in [1e-8, 1e-9, 1e-10, 1e-12] {
        let b = g4::Bivector::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0 + d);
        check_exp(b, b.exp(), "G4 e12 + (1 + δ) e34");
        let v: Vec<g4::Vector> = (0..4)
            .map(|_| g4::Vector::from_array(rng.floats(4, 1.0).try_into().unwrap()))
            .collect();
        let r: g4::Even = ((v[0] * v[1]) * (v[2] * v[3])).normalized().unwrap();
        let b = r >> g4::Bivector::new(0.8, 0.0, 0.0, 0.0, 0.0, 0.8 * (1.0 + d));
        check_exp(b, b.exp(), "G4 rotated nearly isoclinic");
    }
}
