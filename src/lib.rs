//! Compile-time typed geometric algebra.
//!
//! [`algebra!`] generates, for any signature `G(p, q, r)` or non-orthogonal basis,
//! one `Copy` struct per declared type storing only its blades, and every product
//! between them with the result type worked out at expansion time. The engine it runs
//! on, and the dense multivector every typed product is checked against, are
//! re-exported from `ga-core`.
#![no_std]

pub use ga_core::*;
pub use ga_macros::algebra;

#[doc(hidden)]
pub use approx;
#[cfg(feature = "bytemuck")]
#[doc(hidden)]
pub use bytemuck;
#[cfg(feature = "serde")]
#[doc(hidden)]
pub use serde;
