ga::algebra! {
    /// Conformal GA in the null basis.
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

#[test]
fn motor_times_motor() {
    use cga::*;
    let m = Motor::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0);
    let n = Motor::new(-1.0, 0.5, 3.0, 2.0, 1.0, -6.0, 2.0, 1.0);
    let p = m * n;
    let d = m.to_dense() * n.to_dense();
    assert_eq!(p.to_dense(), d);
    let x = Point::new(1.0, 2.0, 3.0, 4.0, 5.0);
    let y = m >> x;
    println!("{y}");
}

#[test]
fn exp_log_smoke() {
    use cga::*;
    // A screw: rotation about a line plus translation along it.
    let l = Line::new(0.3, -0.2, 0.5, 0.7, 0.1, -0.4);
    let m = l.exp();
    let d = m.to_dense();
    // Taylor series of the dense exp.
    let mut term = Dense::scalar(1.0);
    let mut sum = Dense::scalar(1.0);
    for k in 1..40 {
        term = term * l.to_dense();
        term = term.scale(1.0 / k as f64);
        sum = sum + term;
    }
    for i in 0..32 {
        assert!((sum[i] - d[i]).abs() < 1e-12, "{i}: {} vs {}", sum[i], d[i]);
    }
    let r = Rotor::new(0.6, 0.0, 0.0, 0.8);
    let lr = r.log();
    let back = lr.exp();
    assert!((Motor::from(r).to_dense() - back.to_dense())
        .coeffs
        .iter()
        .all(|c: &f64| c.abs() < 1e-14));
    println!("{m} | {lr}");
}
