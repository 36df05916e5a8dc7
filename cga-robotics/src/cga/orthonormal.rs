//! G(4,1,0) in the orthonormal basis `e1 … e5` (`e4² = 1`, `e5² = −1`), and the exact
//! change of basis to and from the null basis. For checking against libraries that
//! use `e4, e5`, and for users who start from them.

use std::sync::OnceLock;

ga::algebra! {
    /// The generated types of G(4,1,0) in the orthonormal basis.
    pub mod algebra {
        basis = (4, 1, 0);
        types {
            /// A scalar.
            Scalar = [1];
            /// A grade-1 vector.
            Vector = [e1, e2, e3, e4, e5];
            /// A line-type bivector (`e∞ = e4 + e5` spelled out).
            Line = [e12, e13, e23, e14, e24, e34, e15, e25, e35];
            /// A rotor.
            #[versor] Rotor = [1, e12, e13, e23];
            /// A translator (`1 − ½ t e∞`).
            #[versor] Translator = [1, e14, e24, e34, e15, e25, e35];
            /// A motor: twelve components in this basis against eight in the null basis.
            #[versor] Motor = [1, e12, e13, e23, e14, e24, e34, e15, e25, e35, e1234, e1235];
        }
    }
}

pub use algebra::Dense;

fn null_basis() -> &'static ga::Basis {
    static BASIS: OnceLock<ga::Basis> = OnceLock::new();
    BASIS.get_or_init(|| {
        let (z, o, h) = (
            ga::Rational::from_integer(0),
            ga::Rational::from_integer(1),
            ga::Rational::new(1, 2),
        );
        ga::Basis::with_change(
            &["e1", "e2", "e3", "e4", "e5"],
            &[1, 1, 1, 1, -1],
            &[
                ("eo", vec![z, z, z, -h, h]),
                ("e1", vec![o, z, z, z, z]),
                ("e2", vec![z, o, z, z, z]),
                ("e3", vec![z, z, o, z, z]),
                ("ei", vec![z, z, z, o, o]),
            ],
        )
        .expect("the conformal null basis is a valid basis change")
    })
}

fn ratio(c: &ga::Rational) -> f64 {
    *c.numer() as f64 / *c.denom() as f64
}

/// A null-basis multivector in the orthonormal basis (exact for dyadic coefficients).
pub fn from_null(x: &super::Dense) -> Dense {
    let basis = null_basis();
    let mut out = Dense::zero();
    for (blade, c) in x.coeffs.iter().enumerate() {
        if *c != 0.0 {
            for (k, r) in basis.blade_to_orthonormal(blade) {
                out.coeffs[*k] += c * ratio(r);
            }
        }
    }
    out
}

/// An orthonormal-basis multivector in the null basis.
pub fn to_null(x: &Dense) -> super::Dense {
    let basis = null_basis();
    let mut out = super::Dense::zero();
    for (blade, c) in x.coeffs.iter().enumerate() {
        if *c != 0.0 {
            for (k, r) in basis.orthonormal_to_blade(blade) {
                out.coeffs[*k] += c * ratio(r);
            }
        }
    }
    out
}
