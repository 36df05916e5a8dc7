//! The conformal layer's checks: the spec's convention tests, literally, and
//! property tests against Euclidean geometry, nalgebra and the dense product.

use super::*;
use ga::{Commutator, Geometric};
use nalgebra::{Isometry3, Point3, Unit, Vector3};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

fn close(a: &Dense, b: &Dense, tol: f64) -> bool {
    a.coeffs
        .iter()
        .zip(&b.coeffs)
        .all(|(x, y)| (x - y).abs() <= tol * (1.0 + y.abs()))
}

fn point() -> impl Strategy<Value = Point3<f64>> {
    (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64).prop_map(|(x, y, z)| Point3::new(x, y, z))
}

fn unit() -> impl Strategy<Value = Unit<Vector3<f64>>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("non-zero", |(x, y, z)| x * x + y * y + z * z > 0.01)
        .prop_map(|(x, y, z)| Unit::new_normalize(Vector3::new(x, y, z)))
}

fn isometry() -> impl Strategy<Value = Isometry3<f64>> {
    (point(), unit(), -PI..PI)
        .prop_map(|(t, axis, angle)| Isometry3::new(t.coords, axis.into_inner() * angle))
}

#[test]
fn rotor_about_e3_maps_e1_to_e2() {
    let r = Rotor::from_axis_angle(&Vector3::z_axis(), FRAC_PI_2);
    assert_eq!(r.e12, -(FRAC_PI_2 / 2.0).sin());
    let y = r >> up(&Point3::new(1.0, 0.0, 0.0));
    let expected = up(&Point3::new(0.0, 1.0, 0.0));
    for (a, b) in y.to_array().iter().zip(expected.to_array()) {
        assert!((a - b).abs() < 1e-15, "{y} vs {expected}");
    }
}

#[test]
fn null_basis_metric() {
    let eo = Point::new(1.0, 0.0, 0.0, 0.0, 0.0);
    let ei = Point::new(0.0, 0.0, 0.0, 0.0, 1.0);
    assert_eq!(eo.fat_dot_scalar(eo), 0.0);
    assert_eq!(ei.fat_dot_scalar(ei), 0.0);
    assert_eq!(eo.fat_dot_scalar(ei), -1.0);
}

#[test]
fn line_forms_agree() {
    // The paper's joint 1 axis: L1 = e23 + ei (x1 · e23), x1 = (0, 25, 0).
    let x = Point3::new(0.0, 25.0, 0.0);
    let b = Line::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
    let paper = Line::from_paper(&x, b);
    let direct = Line::from_point_direction(&x, &Vector3::x());
    assert_eq!(paper, direct);
    assert_eq!(direct.direction(), Vector3::x());
}

#[test]
fn commutator_of_lines_is_a_line() {
    let a = Line::from_point_direction(&Point3::new(1.0, 0.0, 0.0), &Vector3::y());
    let b = Line::from_point_direction(&Point3::new(0.0, 2.0, 1.0), &Vector3::z());
    let c: Line = a.commutator(b);
    let dense = (a.to_dense() * b.to_dense() - b.to_dense() * a.to_dense()).scale(0.5);
    assert!(close(&c.to_dense(), &dense, 0.0));
}

#[test]
fn motor_at_half_turn_and_zero() {
    for angle in [0.0, 1e-9, PI, PI - 1e-9, -PI + 1e-9] {
        let m = Motor::about_line(&Point3::new(0.3, -1.0, 2.0), &Vector3::y_axis(), angle);
        let back = m.log().exp();
        assert!(
            close(&back.to_dense(), &m.to_dense(), 1e-12),
            "angle {angle}: {m} vs {back}"
        );
    }
    let t: Motor = Translator::from_vector(&Vector3::new(1.0, -2.0, 0.5)).into();
    assert!(close(&t.log().exp().to_dense(), &t.to_dense(), 1e-15));
    assert_eq!(Motor::identity().log(), Line::zero());
}

#[test]
fn normalisation_removes_drift() {
    let m = Motor::from_isometry(&Isometry3::new(
        Vector3::new(1.0, 2.0, 3.0),
        Vector3::new(0.2, 0.4, -0.1),
    ));
    let drifted = Motor::from_array(m.to_array().map(|c| c * 1.01 + 1e-3));
    let n = drifted.normalized_motor().unwrap();
    let nn: Motor = n * n.reverse();
    assert!(
        (nn.scalar - 1.0).abs() < 1e-14 && nn.e123i.abs() < 1e-14,
        "{nn}"
    );
    for c in [nn.e12, nn.e13, nn.e23, nn.e1i, nn.e2i, nn.e3i] {
        assert!(c.abs() < 1e-14);
    }
}

#[test]
fn meet_and_distances() {
    let a = Line::from_point_direction(
        &Point3::new(1.0, 2.0, 3.0),
        &Vector3::new(1.0, 1.0, 0.0).normalize(),
    );
    let b = Line::from_point_direction(&Point3::new(1.0, 2.0, 3.0), &Vector3::z());
    let p = a.meet(b, 1e-12).unwrap();
    assert!((p - Point3::new(1.0, 2.0, 3.0)).norm() < 1e-12);
    let skew = Line::from_point_direction(&Point3::new(0.0, 0.0, 1.0), &Vector3::x());
    let c = Line::from_point_direction(&Point3::origin(), &Vector3::y());
    assert!(skew.meet(c, 1e-9).is_none());
    let planes = DualPlane::from_normal_distance(&Vector3::x_axis(), 1.0)
        .meet(DualPlane::from_normal_distance(&Vector3::y_axis(), 2.0));
    // The planes x = 1 and y = 2 meet in the line through (1, 2, 0) along ±z.
    assert!(planes.distance(&Point3::new(1.0, 2.0, 7.0)) < 1e-12);
    assert!(planes.direction().cross(&Vector3::z()).norm() < 1e-12);
}

#[test]
fn orthonormal_round_trip() {
    let m = Motor::from_isometry(&Isometry3::new(
        Vector3::new(1.0, 2.0, 3.0),
        Vector3::new(0.2, 0.4, -0.1),
    ));
    let d = m.to_dense();
    let o = orthonormal::from_null(&d);
    assert!(close(&orthonormal::to_null(&o), &d, 1e-15));
    // The same motor applied in either basis gives the same point.
    let x = up(&Point3::new(0.5, -0.25, 2.0)).to_dense();
    let xo = orthonormal::from_null(&x);
    let ortho = o * xo * o.reverse();
    let null = m.to_dense() * x * m.to_dense().reverse();
    assert!(close(&orthonormal::to_null(&ortho), &null, 1e-12));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn down_up_is_identity(x in point()) {
        prop_assert!((down(up(&x)).unwrap() - x).norm() < 1e-15);
        prop_assert!((down(up(&x).scale(-2.5)).unwrap() - x).norm() < 1e-14);
    }

    #[test]
    fn inner_product_is_distance(x in point(), y in point()) {
        let ip = up(&x).fat_dot_scalar(up(&y));
        prop_assert!((ip + 0.5 * (x - y).norm_squared()).abs() < 1e-12);
    }

    #[test]
    fn translator_translates(x in point(), t in point()) {
        let y = Translator::from_vector(&t.coords) >> up(&x);
        let expected = up(&(x + t.coords));
        prop_assert!(close(&y.to_dense(), &expected.to_dense(), 1e-13));
    }

    #[test]
    fn motor_about_line_fixes_the_line(a in point(), n in unit(), angle in -PI..PI, s in -3.0..3.0f64, x in point()) {
        let m = Motor::about_line(&a, &n, angle);
        let on = a + n.into_inner() * s;
        prop_assert!((down(m >> up(&on)).unwrap() - on).norm() < 1e-12);
        // Off the line: a rotation by `angle` about it.
        let iso = Isometry3::rotation_wrt_point(nalgebra::UnitQuaternion::from_axis_angle(&n, angle), a);
        prop_assert!((down(m >> up(&x)).unwrap() - iso * x).norm() < 1e-12);
    }

    #[test]
    fn composition_matches_isometries(a in isometry(), b in isometry(), x in point()) {
        let (ma, mb) = (Motor::from_isometry(&a), Motor::from_isometry(&b));
        let mab = ma * mb;
        prop_assert!((down(mab >> up(&x)).unwrap() - (a * b) * x).norm() < 1e-11);
        let iso = mab.to_isometry();
        prop_assert!((iso.translation.vector - (a * b).translation.vector).norm() < 1e-11);
        prop_assert!(iso.rotation.angle_to(&(a * b).rotation) < 1e-11);
        // Batch action.
        prop_assert!((mab.action().apply(&x) - (a * b) * x).norm() < 1e-11);
    }

    #[test]
    fn exp_log_round_trip(m in isometry(), small in -1e-7..1e-7f64, t in point()) {
        let m = Motor::from_isometry(&m);
        prop_assert!(close(&m.log().exp().to_dense(), &m.to_dense(), 1e-12));
        // Near zero angle and near a half turn, and pure translations.
        let axis = Vector3::z_axis();
        for angle in [small, PI - small.abs()] {
            let m = Motor::from_rotation_translation(&nalgebra::UnitQuaternion::from_axis_angle(&axis, angle), &t.coords);
            prop_assert!(close(&m.log().exp().to_dense(), &m.to_dense(), 1e-12));
        }
    }

    #[test]
    fn sandwich_equals_generic_and_orthonormal(m in isometry(), x in point(), a in point(), n in unit()) {
        let m = Motor::from_isometry(&m);
        let p = up(&x);
        let full = m.to_dense() * p.to_dense() * m.to_dense().reverse();
        prop_assert!(close(&(m >> p).to_dense(), &full, 1e-12));
        let l = Line::from_point_direction(&a, &n);
        let full = m.to_dense() * l.to_dense() * m.to_dense().reverse();
        prop_assert!(close(&(m >> l).to_dense(), &full, 1e-12));
        let o = orthonormal::from_null(&m.to_dense());
        let ortho = o * orthonormal::from_null(&l.to_dense()) * o.reverse();
        prop_assert!(close(&orthonormal::to_null(&ortho), &full, 1e-12));
    }

    #[test]
    fn distances_match_euclid(x in point(), y in point(), a in point(), n in unit(), d in -2.0..2.0f64) {
        prop_assert!((up(&x).distance_squared(up(&y)) - (x - y).norm_squared()).abs() < 1e-11);
        let l = Line::from_point_direction(&a, &n);
        let foot = a + n.into_inner() * (x - a).dot(&n);
        prop_assert!((l.distance(&x) - (x - foot).norm()).abs() < 1e-11);
        prop_assert!((l.project(&x) - foot).norm() < 1e-11);
        let plane = DualPlane::from_normal_distance(&n, d);
        prop_assert!((plane.signed_distance(&x) - (x.coords.dot(&n) - d)).abs() < 1e-12);
        let s = DualSphere::from_center_radius(&a, 1.5);
        prop_assert!((s.radius_squared() - 2.25).abs() < 1e-12);
        prop_assert!(s.contains(up(&(a + n.into_inner() * 1.5)), 1e-12));
    }

    #[test]
    fn meet_of_intersecting_lines(p in point(), n1 in unit(), n2 in unit(), s in -2.0..2.0f64, t in -2.0..2.0f64) {
        prop_assume!(n1.cross(&n2).norm() > 0.1);
        let a = Line::from_point_direction(&(p + n1.into_inner() * s), &n1);
        let b = Line::from_point_direction(&(p + n2.into_inner() * t), &n2);
        let x = a.meet(b, 1e-9).unwrap();
        prop_assert!((x - p).norm() < 1e-10);
    }

    #[test]
    fn interpolation_ends(a in isometry(), b in isometry()) {
        let (ma, mb) = (Motor::from_isometry(&a), Motor::from_isometry(&b));
        prop_assert!(close(&ma.interpolate(mb, 0.0).to_dense(), &ma.to_dense(), 1e-12));
        let end = ma.interpolate(mb, 1.0);
        // ±M are the same motion.
        let same = close(&end.to_dense(), &mb.to_dense(), 1e-10) || close(&end.to_dense(), &(-mb).to_dense(), 1e-10);
        prop_assert!(same, "{end} vs {mb}");
    }

    #[test]
    fn line_exp_is_screw(a in point(), n in unit(), angle in -3.0..3.0f64) {
        let l = Line::from_point_direction(&a, &n);
        let m = l.scale(-0.5 * angle).exp();
        prop_assert!(close(&m.to_dense(), &l.motor(angle).to_dense(), 1e-12));
        let _: Motor = l.geometric(l);
    }
}
