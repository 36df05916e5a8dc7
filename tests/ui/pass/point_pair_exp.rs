// `exp` of the general conformal bivector (a point pair's blades, all ten bivectors
// of G(4,1,0)) in closed form, against its Taylor series. Fails to compile while
// ga-macros generates no `exp` for this type (see tests/macro_errors.rs).
ga::algebra! {
    pub mod cga {
        orthonormal = [e1 = 1, e2 = 1, e3 = 1, e4 = 1, e5 = -1];
        basis = [eo = (e5 - e4) / 2, e1, e2, e3, ei = e4 + e5];
        types {
            Scalar = [1];
            PointPair = [eo1, eo2, eo3, eoi, e12, e13, e23, e1i, e2i, e3i];
            #[versor] EvenVersor = [1, eo1, eo2, eo3, eoi, e12, e13, e23, e1i, e2i, e3i, eo123, eo12i, eo13i, eo23i, e123i];
        }
    }
}

fn main() {
    let b = cga::PointPair::new(0.3, -0.2, 0.5, 0.7, 0.1, -0.4, 0.2, 0.6, -0.3, 0.25);
    let got = b.exp().to_dense();
    let mut term = cga::Dense::scalar(1.0);
    let mut sum = term;
    for k in 1..40 {
        term = (term * b.to_dense()).scale(1.0 / k as f64);
        sum = sum + term;
    }
    for i in 0..32 {
        assert!(
            (got[i] - sum[i]).abs() < 1e-12,
            "{i}: {} vs {}",
            got[i],
            sum[i]
        );
    }
}
