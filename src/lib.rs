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
//! use ga::{Geometric, LeftContraction}; // the named product methods are trait methods
//! use pga::{Bivector, Motor, Scalar, Vector};
//! let a = Vector::new(0.0, 1.0, 0.0, 0.0);
//! let b = Vector::new(0.0, 0.0, 1.0, 0.0);
//! let r: Motor = a * b; // the result type is found at expansion time
//! assert_eq!(r.e12, 1.0);
//! assert_eq!(a.geometric(b), r);
//! let line: Bivector = a ^ b;
//! assert_eq!(format!("{line}"), "e12");
//! assert_eq!((r * r.reverse()).scalar, 1.0);
//! // Identically zero (grade 2 contracted onto grade 1): the smallest declared type.
//! let zero: Scalar = line.left_contraction(a);
//! assert_eq!(zero, Scalar::zero());
//! // `const` constructors and constants (`ZERO`, and `ONE` for types holding the scalar).
//! const IDENTITY: Motor = <Motor>::ONE;
//! const E1: Vector = Vector::new(0.0, 1.0, 0.0, 0.0);
//! assert_eq!(IDENTITY * E1, E1 * IDENTITY);
//! assert_eq!(<Vector<f32>>::ZERO.to_array(), [0.0; 4]);
//! ```
//!
//! - `basis = (p, q, r);` the default basis `e1 … en`; `basis = [name = square, …];`
//!   named vectors in any order; or `orthonormal = [e1 = 1, …, e5 = -1];` with
//!   `basis = [eo = (e5 - e4) / 2, e1, e2, e3, ei = e4 + e5];` for a basis of
//!   combinations (products are computed exactly through the orthonormal basis).
//! - `types { Name = [blades…]; … }`: a blade is `1` (the scalar, field `scalar`) or its
//!   vectors' names in order, joined (`e1e2`, or compactly `e12`; `e1i` for `e1 ∧ ei`).
//!   `e31` stores the coefficient of `e3 ∧ e1 = −e13`. `#[versor]` adds `>>` (see
//!   *Applying a versor* below), `inverse` and `sandwich`;
//!   `#[versor(closed_form = [Point, Line])]` also picks how `>>` is computed.
//! - `products = [geometric, outer, left_contraction, right_contraction,
//!   scalar_product, fat_dot, commutator, regressive, sum];` (optional) generates only
//!   the products listed, named like their methods (`sum` is `+` and `-`). The old
//!   spelling `scalar` for `scalar_product` still works, with a deprecation warning.
//! - `crate = path;` (optional) names this crate in generated code if it is renamed.
//!
//! Every mistake in the input is a compile error at the offending token, all of them
//! at once, and the module is still emitted with its types as stand-ins so the code
//! using it gets no follow-on errors. Type names the generated code needs are refused:
//! `T` and `B` (its type parameters), `Dense`, the prelude's names (`Option`, `From`,
//! …), the primitive types, and the algebra's marker type (the module's name in
//! UpperCamelCase, which must not be one of these either).
//!
//! ## Result types
//!
//! The result type of every product (and of `exp`, `!`, sums) is the **smallest
//! declared type holding every blade the result can have** (terms that cancel
//! identically are left out), **ties to the type declared first**; if no declared type
//! holds them, the dense multivector `Dense`. So of two types with the same blades,
//! such as a conformal `Point = [eo, e1, e2, e3, ei]` declared before `DualSphere =
//! [eo, e1, e2, e3, ei]`, products giving a vector return `Point`: convert with
//! `DualSphere::from(p)` (types whose blades nest convert with `From`; the generated
//! docs of such types say which one products return). A product that is **identically
//! zero** for the types (say `Bivector::left_contraction(Vector)`, grade 2 into
//! grade 1) has no blades: it returns the smallest declared type (the first of the
//! fewest blades), all zero.
//!
//! ## Generated items
//!
//! Per type: pub fields named as declared, `new`, `from_array` and `to_array` (`const
//! fn`), `zero`, `one` (types holding the scalar), the constants `ZERO` and `ONE` on
//! `Type<f64>` and `Type<f32>` (write `<Motor>::ONE` or `Motor::<f32>::ONE`), `to_dense`,
//! `from_dense` (a projection), `scale`, `reverse`, `involute`, `conjugate`, `grade`,
//! `norm_squared`, `norm`, `normalized`, `right_complement`, `exp` (bivector types,
//! closed form by the invariant decomposition; it returns the smallest type holding
//! the scalar and the bivector's blades, e.g. a line's `exp` is a motor), `log` (simple
//! rotors `c + B` with `B²` a scalar; it returns **the bivector type**: the smallest
//! declared type made of bivectors only that holds `B`'s blades, and is not generated
//! if there is none), `Display`, `Debug`, `PartialEq`, `approx` traits, `From`
//! widenings, and with the `serde`/`bytemuck` features their derives (`#[repr(C)]`
//! always). As in `glam`, the methods (and the product traits' methods) are
//! `#[must_use]`, the types themselves are not (`black_box(a * b);` stays quiet).
//!
//! Per pair of types, the products as methods of the traits [`Geometric`], [`Outer`],
//! [`LeftContraction`], [`RightContraction`], [`ScalarProduct`], [`FatDot`],
//! [`Commutator`], [`Regressive`] and, for versors, [`Apply`]. **These named methods
//! need their trait in scope**: `use ga::*;`, or `use ga::Geometric;` for
//! `a.geometric(b)`. Operators and the inherent methods above need no import.
//!
//! # Operators
//!
//! | Rust | meaning |
//! | --- | --- |
//! | `a * b` | geometric product (and scaling by `f32`/`f64`) |
//! | `a ^ b` | outer product |
//! | `a \| b` | symmetric inner product (`fat_dot`) |
//! | `a & b` | regressive product |
//! | `a >> b` | apply a versor: `a b ã` in `b`'s type, only for types closed under the versor |
//! | `!a` | right complement |
//! | `-a`, `a + b`, `a - b` | as usual (sums between nested types) |
//!
//! # Applying a versor: `>>`
//!
//! `a >> b` ([`Apply`]) returns `a b ã` in `b`'s own type. It is generated for a
//! versor type `V` and a type `B` only when every versor of `V` maps `B` into
//! itself, so that nothing of `a b ã` is dropped; the macro decides this exactly at
//! expansion time (`B` closed under the commutator with each bivector blade of `V`,
//! the reflections in its vectors and its invertible blades: the proof and its
//! assumption are in `ga-macros`' `expand/versor/closure.rs`). For any other pair `>>` is a
//! compile error saying so, and `a.sandwich(b)` gives the full `a b ã` as a dense
//! multivector. Each versor type lists its pairs in `APPLIES_TO`
//! (`Motor::<f64>::APPLIES_TO`), and its docs name the types it refuses and why.
//!
//! In the conformal algebra of `cga-robotics` (null basis):
//!
//! | versor | `>>` applies to | no `>>` |
//! | --- | --- | --- |
//! | `Rotor` | every type: `Scalar`, `Point`, `DualSphere`, `DualPlane`, `FlatPoint`, `Line`, `PointPair`, `Circle`, `Sphere`, `Pseudoscalar`, `Rotor`, `Translator`, `Motor`, `EvenVersor`, `OddVersor` | – |
//! | `Translator` | every type but `Rotor` | `Rotor` (a translation moves `e12` to `e12 + … e2i`) |
//! | `Motor` | every type but `Rotor` | `Rotor` (likewise) |
//!
//! With `EvenVersor` as a versor type (the conformal transformations), `>>` applies
//! to `Scalar`, `Point`, `DualSphere`, `PointPair`, `Circle`, `Sphere`,
//! `Pseudoscalar`, `EvenVersor` and `OddVersor` (whole grades), not to flats such as
//! `Line` or `DualPlane` (a dilation or an inversion moves them off `ei`).
//!
//! How `>>` is computed is chosen per pair, by the fewest multiplies plus additions:
//! one closed-form expression (each output blade a quadratic form in the versor's
//! coefficients, the monomials shared; 57 multiplies for the conformal motor on a
//! point), or two geometric products `(a b) ã` (the second computing only `B`'s
//! blades, or the generated typed products when they already give the result; 72
//! multiplies for the motor on a line). Timed side by side, this picks the faster
//! way; for large types it is always the products, whose code grows as the square
//! of the sizes instead of the cube (the closed form is not built past 16 384
//! coefficient triples `|V|² |B|`). `#[versor(closed_form = [Point, Line])]`
//! overrides the choice: exactly the listed types (each must be closed) get the
//! closed form, the others the products. Each `Apply` impl's doc comment states the
//! way and its counts. `#[versor(apply = [Point, Line])]` generates `>>` for the listed
//! types only (each must be closed): for large algebras, with `products = [...]`, it
//! keeps the expansion to what a program uses.
#![no_std]
#![cfg_attr(docsrs, feature(doc_cfg))]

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
