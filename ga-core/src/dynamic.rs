//! The dense multivector whose algebra is run-time data (for example read from a file).

use crate::basis::{Basis, BasisError};
use crate::blade;
use crate::dense::Term;
use crate::ops::{Product, Unary};
use crate::scalar::Scalar;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;
use num_traits::Signed;

/// An algebra whose basis is known only at run time, with its geometric-product table
/// precomputed. Multivectors are slices of `2ⁿ` coefficients indexed by blade bitmask.
///
/// ```
/// use ga_core::{DynAlgebra, Product};
/// let g3 = DynAlgebra::signature(3, 0, 0).unwrap();
/// let e1 = g3.basis_blade::<f64>(0b001);
/// let e2 = g3.basis_blade::<f64>(0b010);
/// let e12 = g3.product(Product::Geometric, &e1, &e2);
/// assert_eq!(e12[0b011], 1.0);
/// ```
#[derive(Clone, Debug)]
pub struct DynAlgebra {
    basis: Basis,
    table: Vec<Term>,
}

impl DynAlgebra {
    /// The default basis of `G(p, q, r)`.
    pub fn signature(p: usize, q: usize, r: usize) -> Result<Self, BasisError> {
        Ok(Self::new(Basis::signature(p, q, r)?))
    }

    /// An orthogonal basis with these squares, named `e1 … en`.
    pub fn from_squares(squares: &[i64]) -> Result<Self, BasisError> {
        let names: Vec<String> = (1..=squares.len())
            .map(|i| alloc::format!("e{i}"))
            .collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        Ok(Self::new(Basis::orthogonal(&refs, squares)?))
    }

    /// The algebra of any basis.
    pub fn new(basis: Basis) -> Self {
        let table = basis
            .geometric_table()
            .into_iter()
            .map(|(a, b, k, c)| Term {
                a,
                b,
                k,
                num: *c.numer(),
                den: *c.denom(),
            })
            .collect();
        DynAlgebra { basis, table }
    }

    /// The basis.
    pub fn basis(&self) -> &Basis {
        &self.basis
    }

    /// The number of basis vectors.
    pub fn dim(&self) -> usize {
        self.basis.dim()
    }

    /// The number of coefficients of a multivector, `2ⁿ`.
    pub fn size(&self) -> usize {
        self.basis.size()
    }

    /// Zero.
    pub fn zero<T: Scalar>(&self) -> Vec<T> {
        vec![T::zero(); self.size()]
    }

    /// A basis blade.
    pub fn basis_blade<T: Scalar>(&self, blade: usize) -> Vec<T> {
        let mut v = self.zero();
        v[blade] = T::one();
        v
    }

    /// A product of two multivectors, into a new vector.
    ///
    /// # Panics
    /// If a slice does not have [`size`](Self::size) coefficients.
    pub fn product<T: Scalar>(&self, op: Product, a: &[T], b: &[T]) -> Vec<T> {
        let mut out = self.zero();
        self.product_into(op, a, b, &mut out);
        out
    }

    /// A product of two multivectors into `out` (overwritten), without allocating for
    /// the grade-selecting products.
    ///
    /// # Panics
    /// If a slice does not have [`size`](Self::size) coefficients.
    pub fn product_into<T: Scalar>(&self, op: Product, a: &[T], b: &[T], out: &mut [T]) {
        let n = self.size();
        assert!(
            a.len() == n && b.len() == n && out.len() == n,
            "multivector size mismatch"
        );
        out.iter_mut().for_each(|c| *c = T::zero());
        match op {
            Product::Commutator => {
                let ab = self.product(Product::Geometric, a, b);
                let ba = self.product(Product::Geometric, b, a);
                let two = T::one() + T::one();
                for k in 0..n {
                    out[k] = (ab[k] - ba[k]) / two;
                }
            }
            Product::Regressive => {
                let ja = self.unary(Unary::RightComplement, a);
                let jb = self.unary(Unary::RightComplement, b);
                let w = self.product(Product::Outer, &ja, &jb);
                for (k, c) in w.into_iter().enumerate() {
                    let (s, j) = blade::inverse_right_complement(k, self.dim());
                    out[j] = if s > 0 { c } else { -c };
                }
            }
            Product::Outer => {
                for (x, &cx) in a.iter().enumerate() {
                    for (y, &cy) in b.iter().enumerate() {
                        let (s, k) = blade::outer_product(x, y);
                        if s > 0 {
                            out[k] = out[k] + cx * cy;
                        } else if s < 0 {
                            out[k] = out[k] - cx * cy;
                        }
                    }
                }
            }
            _ => {
                for t in &self.table {
                    let keep = op.keeps(blade::grade(t.a), blade::grade(t.b), blade::grade(t.k));
                    if keep == Some(true) {
                        let x = a[t.a] * b[t.b];
                        out[t.k] = out[t.k] + x * T::from_ratio(t.num, t.den);
                    }
                }
            }
        }
    }

    /// A unary operation.
    pub fn unary<T: Scalar>(&self, op: Unary, a: &[T]) -> Vec<T> {
        let mut out = self.zero();
        for (k, &c) in a.iter().enumerate() {
            let g = blade::grade(k);
            let (s, j) = match op {
                Unary::Reverse => (blade::reverse_sign(g), k),
                Unary::Involute => (blade::involute_sign(g), k),
                Unary::Conjugate => (blade::conjugate_sign(g), k),
                Unary::RightComplement => blade::right_complement(k, self.dim()),
            };
            out[j] = if s > 0 { c } else { -c };
        }
        out
    }

    /// The sandwich `a b ã`.
    pub fn sandwich<T: Scalar>(&self, a: &[T], b: &[T]) -> Vec<T> {
        let ab = self.product(Product::Geometric, a, b);
        self.product(Product::Geometric, &ab, &self.unary(Unary::Reverse, a))
    }

    /// The inverse of a versor, `ã / (a ã)`; `None` unless `a ã` is a non-zero scalar
    /// (to within `tolerance` relative to its size).
    pub fn versor_inverse<T: Scalar + Signed + PartialOrd>(
        &self,
        a: &[T],
        tolerance: T,
    ) -> Option<Vec<T>> {
        let r = self.unary(Unary::Reverse, a);
        let aa = self.product(Product::Geometric, a, &r);
        let s = aa[0];
        let scale = s.abs();
        if s.is_zero() || aa[1..].iter().any(|c| c.abs() > tolerance * scale) {
            return None;
        }
        Some(r.into_iter().map(|c| c / s).collect())
    }
}
