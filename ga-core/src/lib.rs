//! The geometric-algebra engine behind the `algebra!` macro.
//!
//! - [`basis`]: bases (orthogonal in any order, or combinations of an orthonormal
//!   basis such as the conformal null basis) and the exact product of their blades.
//!   The macro calls it at expansion time; it is the single source of truth.
//! - [`dense`]: [`Multivector`], the dense multivector of an algebra known at compile
//!   time ([`Signature`] or a generated marker type).
//! - [`dynamic`]: [`DynAlgebra`], the dense algebra whose signature is run-time data.
//! - [`ops`]: the products as data ([`Product`], [`Unary`]) and as traits
//!   ([`Geometric`], [`Outer`], …) that typed code implements.
//!
//! The crate is `no_std`; the `alloc` feature (on by default through `std`) enables
//! the engine and the run-time algebra. Without `std`, `libm` supplies the
//! transcendental functions.
#![no_std]
#![cfg_attr(docsrs, feature(doc_cfg))]
#![warn(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

#[cfg(feature = "alloc")]
pub mod basis;
pub mod blade;
pub mod dense;
#[cfg(feature = "alloc")]
pub mod dynamic;
pub mod invariants;
pub mod ops;
pub mod scalar;

#[cfg(feature = "alloc")]
pub use basis::{Basis, BasisError, Rational};
pub use dense::{Algebra, Multivector, Signature};
#[cfg(feature = "alloc")]
pub use dynamic::DynAlgebra;
pub use invariants::exp_bivector_coefficients;
pub use ops::{
    Apply, Commutator, FatDot, Geometric, LeftContraction, Outer, Product, Regressive,
    RightContraction, Sandwich, ScalarProduct, Unary,
};
pub use scalar::{exp_coefficients, Scalar};

/// Re-exported so generated code can name `Float` through this crate.
pub use num_traits;
