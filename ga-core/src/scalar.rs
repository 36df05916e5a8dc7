//! The scalar types coefficients can have.

use core::fmt::Debug;
use core::ops::Neg;
use num_traits::{Float, Num, NumCast};

/// A coefficient type: any copyable signed number that can represent small integers
/// (`f32`, `f64`, `i64`, a dual number, …). The products need nothing else.
pub trait Scalar: Copy + PartialEq + Debug + Num + Neg<Output = Self> + NumCast + 'static {
    /// The small integer `k` as this scalar (a constant of a generated expression).
    ///
    /// Every numeric type represents the small constants generated code uses; one that
    /// cannot gives zero rather than panicking.
    #[inline]
    fn from_int(k: i64) -> Self {
        <Self as NumCast>::from(k).unwrap_or_else(Self::zero)
    }

    /// The rational `num / den` as this scalar (exact for floats when `den` is a power
    /// of two; integer types truncate, so only integral tables are exact there).
    #[inline]
    fn from_ratio(num: i64, den: i64) -> Self {
        if den == 1 {
            Self::from_int(num)
        } else {
            Self::from_int(num) / Self::from_int(den)
        }
    }
}

impl<T> Scalar for T where T: Copy + PartialEq + Debug + Num + Neg<Output = T> + NumCast + 'static {}

/// The coefficients `(cos-like, sin-like/√|λ|)` of `exp(B) = c + s B` for a simple
/// bivector with `B² = λ` (scalar): `(cos √−λ, sin √−λ / √−λ)` for `λ < 0`,
/// `(cosh √λ, sinh √λ / √λ)` for `λ > 0`, and the series limit near 0.
#[inline]
pub fn exp_coefficients<T: Float>(lambda: T) -> (T, T) {
    let a = lambda.abs().sqrt();
    let tiny = T::epsilon().sqrt().sqrt();
    if a < tiny {
        // c = 1 + λ/2 + λ²/24, s = 1 + λ/6 + λ²/120: exact to rounding for |λ| < ε^½.
        let half = T::from(0.5).unwrap_or_else(T::one);
        let c = T::one() + lambda * half + lambda * lambda / T::from(24.0).unwrap_or_else(T::one);
        let s = T::one()
            + lambda / T::from(6.0).unwrap_or_else(T::one)
            + lambda * lambda / T::from(120.0).unwrap_or_else(T::one);
        (c, s)
    } else if lambda < T::zero() {
        (a.cos(), a.sin() / a)
    } else {
        (a.cosh(), a.sinh() / a)
    }
}
