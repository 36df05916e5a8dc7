//! Compile-time typed geometric algebra.
//!
//! [`algebra!`] generates, for any signature `G(p, q, r)` or any non-orthogonal basis
//! (such as the conformal null basis), one `Copy` struct per declared type that stores
//! only its blades, and every product between every pair of types as plain arithmetic,
//! with the result type worked out at expansion time by exact symbolic analysis. The
//! engine it runs on ([`Basis`], exact rational blade products), the dense multivector
//! every typed product is checked against ([`Multivector`], [`DynAlgebra`]) and the
//! product traits are re-exported from `ga-core`.
//!
//! # The macro
//!
//! ```
//! ga::algebra! {
//!     /// Projective GA, with the degenerate vector first.
//!     pub mod pga {
//!         basis = [e0 = 0, e1 = 1, e2 = 1, e3 = 1];
//!         types {
//!             Scalar = [1];
//!             Vector = [e0, e1, e2, e3];
//!             Bivector = [e01, e02, e03, e12, e31, e23];
//!             /// A rigid motion.
//!             #[versor] Motor = [1, e01, e02, e03, e12, e31, e23, e0123];
//!         }
//!     }
//! }
//! use pga::{Bivector, Motor, Vector};
//! let a = Vector::new(0.0, 1.0, 0.0, 0.0);
//! let b = Vector::new(0.0, 0.0, 1.0, 0.0);
//! let r: Motor = a * b; // the result type is found at expansion time
//! assert_eq!(r.e12, 1.0);
//! let line: Bivector = a ^ b;
//! assert_eq!(format!("{line}"), "e12");
//! assert_eq!((r * r.reverse()).scalar, 1.0);
//! ```
//!
//! - `basis = (p, q, r);` the default basis `e1 … en`; `basis = [name = square, …];`
//!   named vectors in any order; or `orthonormal = [e1 = 1, …, e5 = -1];` with
//!   `basis = [eo = (e5 - e4) / 2, e1, e2, e3, ei = e4 + e5];` for a basis of
//!   combinations (products are computed exactly through the orthonormal basis).
//! - `types { Name = [blades…]; … }`: a blade is `1` (the scalar, field `scalar`) or its
//!   vectors' names in order, joined (`e1e2`, or compactly `e12`; `e1i` for `e1 ∧ ei`).
//!   `e31` stores the coefficient of `e3 ∧ e1 = −e13`. `#[versor]` adds `>>`,
//!   `inverse` and `sandwich`.
//! - `products = [geometric, outer, …, sum];` (optional) generates only these products.
//! - `crate = path;` (optional) names this crate in generated code if it is renamed.
//!
//! Generated per type: pub fields named as declared, `new`, `zero`, `one`, `from_array`,
//! `to_array`, `to_dense`, `from_dense` (a projection), `scale`, `reverse`, `involute`,
//! `conjugate`, `grade`, `norm_squared`, `norm`, `normalized`, `right_complement`, `exp`
//! (bivector types, closed form by the invariant decomposition), `log` (simple rotors),
//! `Display`, `Debug`, `PartialEq`, `approx` traits, `From` widenings, and with the
//! `serde`/`bytemuck` features their derives (`#[repr(C)]` always). Per pair of types:
//! the traits [`Geometric`], [`Outer`], [`LeftContraction`], [`RightContraction`],
//! [`ScalarProduct`], [`FatDot`], [`Commutator`], [`Regressive`] and, for versors,
//! [`Apply`].
//!
//! # Operators
//!
//! | Rust | meaning |
//! | --- | --- |
//! | `a * b` | geometric product (and scaling by `f32`/`f64`) |
//! | `a ^ b` | outer product |
//! | `a \| b` | symmetric inner product (`fat_dot`) |
//! | `a & b` | regressive product |
//! | `a >> b` | apply a versor: `b`'s type, the closed-form grade-preserving part of `a b ã` |
//! | `!a` | right complement |
//! | `-a`, `a + b`, `a - b` | as usual (sums between nested types) |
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
