//! The algebra engine: a basis (orthogonal or not) and the exact products of its
//! blades, computed with rational arithmetic through an orthonormal basis.
//!
//! This is the single source of truth for every product: the `algebra!` macro calls
//! it at expansion time and the run-time dense algebra builds its tables from it.

use crate::blade;
use crate::ops::{Product, Unary};
use alloc::string::{String, ToString};
use alloc::vec;
use alloc::vec::Vec;
use core::fmt;
use num_rational::Ratio;
use num_traits::{One, Zero};

/// Exact rational coefficients.
pub type Rational = Ratio<i64>;

/// A multivector with exact coefficients, as sorted `(blade, coefficient)` pairs with
/// no zero coefficients.
pub type SparseMv = Vec<(usize, Rational)>;

/// The largest number of basis vectors the engine accepts (tables have `4ⁿ` entries).
pub const MAX_DIM: usize = 10;

/// Why a basis cannot be built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BasisError {
    /// No basis vectors, or more than [`MAX_DIM`].
    BadDimension(usize),
    /// A square other than −1, 0 or +1 for an orthonormal vector.
    BadSquare {
        /// The vector's name.
        name: String,
        /// Its declared square.
        square: i64,
    },
    /// Two vectors share a name.
    DuplicateName(String),
    /// A combination names a vector of the orthonormal basis that does not exist.
    UnknownVector(String),
    /// The combinations are linearly dependent.
    Singular,
    /// The number of combinations differs from the number of orthonormal vectors.
    WrongCount {
        /// Orthonormal vectors.
        expected: usize,
        /// Combinations given.
        found: usize,
    },
}

impl fmt::Display for BasisError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BasisError::BadDimension(n) => {
                write!(f, "an algebra needs 1 to {MAX_DIM} basis vectors, not {n}")
            }
            BasisError::BadSquare { name, square } => write!(
                f,
                "basis vector `{name}` squares to {square}; an orthonormal vector squares to 1, -1 or 0"
            ),
            BasisError::DuplicateName(n) => write!(f, "basis vector `{n}` is declared twice"),
            BasisError::UnknownVector(n) => write!(f, "`{n}` is not a vector of the orthonormal basis"),
            BasisError::Singular => write!(
                f,
                "the basis change is singular: the declared vectors are linearly dependent"
            ),
            BasisError::WrongCount { expected, found } => write!(
                f,
                "the basis needs {expected} vectors (one per orthonormal vector), found {found}"
            ),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for BasisError {}

/// A basis of a geometric algebra: `n` named vectors, each a rational combination of
/// an orthonormal basis whose vectors square to +1, −1 or 0.
///
/// ```
/// use ga_core::basis::{Basis, Rational};
/// // The conformal null basis eo = (e5 − e4)/2, ei = e4 + e5 over G(4,1,0).
/// let h = Rational::new(1, 2);
/// let z = Rational::from_integer(0);
/// let one = Rational::from_integer(1);
/// let basis = Basis::with_change(
///     &["e1", "e2", "e3", "e4", "e5"], &[1, 1, 1, 1, -1],
///     &[("eo", vec![z, z, z, -h, h]), ("e1", vec![one, z, z, z, z]),
///       ("e2", vec![z, one, z, z, z]), ("e3", vec![z, z, one, z, z]),
///       ("ei", vec![z, z, z, one, one])],
/// ).unwrap();
/// // eo · ei = −1: the scalar part of eo ei.
/// let p = basis.geometric(0b00001, 0b10000);
/// assert_eq!(p[0], (0, Rational::from_integer(-1)));
/// ```
#[derive(Clone, Debug)]
pub struct Basis {
    names: Vec<String>,
    ortho_squares: Vec<i8>,
    /// Row `i`: user vector `i` in the orthonormal basis. `None` for the identity.
    change: Option<Vec<Vec<Rational>>>,
    blade_to_ortho: Vec<SparseMv>,
    ortho_to_blade: Vec<SparseMv>,
}

impl Basis {
    /// The default basis of `G(p, q, r)`: `e1 … en`, `p` squaring to +1, then `q` to −1,
    /// then `r` to 0.
    pub fn signature(p: usize, q: usize, r: usize) -> Result<Basis, BasisError> {
        let names: Vec<String> = (1..=p + q + r).map(|i| alloc::format!("e{i}")).collect();
        let squares: Vec<i64> = core::iter::repeat(1)
            .take(p)
            .chain(core::iter::repeat(-1).take(q))
            .chain(core::iter::repeat(0).take(r))
            .collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        Basis::orthogonal(&refs, &squares)
    }

    /// An orthogonal basis of named vectors in the given order with the given squares.
    pub fn orthogonal(names: &[&str], squares: &[i64]) -> Result<Basis, BasisError> {
        let n = names.len();
        if n == 0 || n > MAX_DIM || squares.len() != n {
            return Err(BasisError::BadDimension(n));
        }
        check_names(names)?;
        let mut ortho_squares = Vec::with_capacity(n);
        for (name, &s) in names.iter().zip(squares) {
            if !(-1..=1).contains(&s) {
                return Err(BasisError::BadSquare {
                    name: name.to_string(),
                    square: s,
                });
            }
            ortho_squares.push(s as i8);
        }
        let identity: Vec<SparseMv> = (0..1usize << n)
            .map(|b| vec![(b, Rational::one())])
            .collect();
        Ok(Basis {
            names: names.iter().map(|s| s.to_string()).collect(),
            ortho_squares,
            change: None,
            blade_to_ortho: identity.clone(),
            ortho_to_blade: identity,
        })
    }

    /// A basis of vectors given as combinations of an orthonormal basis
    /// (`ortho_names`, `ortho_squares`): `vectors[i] = (name, coefficients)`, one
    /// coefficient per orthonormal vector.
    pub fn with_change(
        ortho_names: &[&str],
        ortho_squares: &[i64],
        vectors: &[(&str, Vec<Rational>)],
    ) -> Result<Basis, BasisError> {
        let ortho = Basis::orthogonal(ortho_names, ortho_squares)?;
        let n = ortho_names.len();
        if vectors.len() != n {
            return Err(BasisError::WrongCount {
                expected: n,
                found: vectors.len(),
            });
        }
        let names: Vec<&str> = vectors.iter().map(|(name, _)| *name).collect();
        check_names(&names)?;
        let matrix: Vec<Vec<Rational>> = vectors.iter().map(|(_, c)| c.clone()).collect();
        if matrix.iter().any(|row| row.len() != n) {
            return Err(BasisError::WrongCount {
                expected: n,
                found: vectors.len(),
            });
        }
        let inverse = invert(&matrix).ok_or(BasisError::Singular)?;
        let identity = (0..n).all(|i| {
            (0..n).all(|j| {
                matrix[i][j]
                    == if i == j {
                        Rational::one()
                    } else {
                        Rational::zero()
                    }
            })
        });
        let size = 1usize << n;
        let blade_to_ortho = (0..size).map(|b| outermorphism(&matrix, b)).collect();
        let ortho_to_blade = (0..size).map(|b| outermorphism(&inverse, b)).collect();
        Ok(Basis {
            names: names.iter().map(|s| s.to_string()).collect(),
            ortho_squares: ortho.ortho_squares,
            change: if identity { None } else { Some(matrix) },
            blade_to_ortho,
            ortho_to_blade,
        })
    }

    /// The number of basis vectors.
    pub fn dim(&self) -> usize {
        self.names.len()
    }

    /// The number of basis blades, `2ⁿ`.
    pub fn size(&self) -> usize {
        1 << self.dim()
    }

    /// The vectors' names, in declared order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Whether the basis is orthogonal with unit squares (no basis change).
    pub fn is_orthogonal(&self) -> bool {
        self.change.is_none()
    }

    /// The squares of the orthonormal basis vectors (of the declared vectors when
    /// [`is_orthogonal`](Self::is_orthogonal)).
    pub fn orthonormal_squares(&self) -> &[i8] {
        &self.ortho_squares
    }

    /// The basis change: row `i` is declared vector `i` over the orthonormal basis.
    pub fn change(&self) -> Option<&[Vec<Rational>]> {
        self.change.as_deref()
    }

    /// The bilinear form `e_i · e_j` of the declared vectors.
    pub fn metric(&self, i: usize, j: usize) -> Rational {
        let p = self.geometric(1 << i, 1 << j);
        p.iter()
            .find(|(b, _)| *b == 0)
            .map(|(_, c)| *c)
            .unwrap_or_else(Rational::zero)
    }

    /// A declared blade over the orthonormal basis.
    pub fn blade_to_orthonormal(&self, blade: usize) -> &SparseMv {
        &self.blade_to_ortho[blade]
    }

    /// An orthonormal blade over the declared blades.
    pub fn orthonormal_to_blade(&self, blade: usize) -> &SparseMv {
        &self.ortho_to_blade[blade]
    }

    /// The geometric product of two declared basis blades, exactly.
    pub fn geometric(&self, a: usize, b: usize) -> SparseMv {
        if self.change.is_none() {
            let (s, k) = blade::orthogonal_product(a, b, |i| self.ortho_squares[i]);
            return if s == 0 {
                Vec::new()
            } else {
                vec![(k, Rational::from_integer(s as i64))]
            };
        }
        let mut ortho = vec![Rational::zero(); self.size()];
        for &(x, cx) in &self.blade_to_ortho[a] {
            for &(y, cy) in &self.blade_to_ortho[b] {
                let (s, k) = blade::orthogonal_product(x, y, |i| self.ortho_squares[i]);
                if s != 0 {
                    ortho[k] += cx * cy * Rational::from_integer(s as i64);
                }
            }
        }
        let mut out = vec![Rational::zero(); self.size()];
        for (k, c) in ortho.iter().enumerate() {
            if !c.is_zero() {
                for &(b, cb) in &self.ortho_to_blade[k] {
                    out[b] += *c * cb;
                }
            }
        }
        sparse(&out)
    }

    /// A product of two declared basis blades, exactly.
    pub fn product(&self, op: Product, a: usize, b: usize) -> SparseMv {
        let (ga, gb) = (blade::grade(a), blade::grade(b));
        match op {
            Product::Commutator => {
                let ab = self.geometric(a, b);
                let ba = self.geometric(b, a);
                let half = Rational::new(1, 2);
                combine(&ab, &ba, half, -half)
            }
            Product::Outer => {
                let (s, k) = blade::outer_product(a, b);
                if s == 0 {
                    Vec::new()
                } else {
                    vec![(k, Rational::from_integer(s as i64))]
                }
            }
            Product::Regressive => {
                let n = self.dim();
                let (sa, ca) = blade::right_complement(a, n);
                let (sb, cb) = blade::right_complement(b, n);
                let (sw, w) = blade::outer_product(ca, cb);
                if sw == 0 {
                    return Vec::new();
                }
                let (si, k) = blade::inverse_right_complement(w, n);
                vec![(k, Rational::from_integer((sa * sb * sw * si) as i64))]
            }
            _ => {
                let mut p = self.geometric(a, b);
                p.retain(|(k, _)| op.keeps(ga, gb, blade::grade(*k)) == Some(true));
                p
            }
        }
    }

    /// A unary operation on a declared basis blade, exactly.
    pub fn unary(&self, op: Unary, a: usize) -> SparseMv {
        let g = blade::grade(a);
        let (s, k) = match op {
            Unary::Reverse => (blade::reverse_sign(g), a),
            Unary::Involute => (blade::involute_sign(g), a),
            Unary::Conjugate => (blade::conjugate_sign(g), a),
            Unary::RightComplement => blade::right_complement(a, self.dim()),
        };
        vec![(k, Rational::from_integer(s as i64))]
    }

    /// A product of two exact multivectors.
    pub fn product_mv(&self, op: Product, a: &SparseMv, b: &SparseMv) -> SparseMv {
        let mut out = vec![Rational::zero(); self.size()];
        for &(x, cx) in a {
            for &(y, cy) in b {
                for (k, c) in self.product(op, x, y) {
                    out[k] += cx * cy * c;
                }
            }
        }
        sparse(&out)
    }

    /// A unary operation on an exact multivector.
    pub fn unary_mv(&self, op: Unary, a: &SparseMv) -> SparseMv {
        let mut out = vec![Rational::zero(); self.size()];
        for &(x, cx) in a {
            for (k, c) in self.unary(op, x) {
                out[k] += cx * c;
            }
        }
        sparse(&out)
    }

    /// The geometric-product table of the declared basis: every non-zero term
    /// `e_a e_b ∋ c e_k` as `(a, b, k, c)`, sorted by `(a, b, k)`.
    pub fn geometric_table(&self) -> Vec<(usize, usize, usize, Rational)> {
        let mut table = Vec::new();
        for a in 0..self.size() {
            for b in 0..self.size() {
                for (k, c) in self.geometric(a, b) {
                    table.push((a, b, k, c));
                }
            }
        }
        table
    }

    /// The conventional name of a declared blade: the vectors' names joined, with a
    /// shared `e` prefix written once (`e1 ∧ e2` is `e12`, `e1 ∧ ei` is `e1i`); `1` for
    /// the scalar.
    pub fn blade_name(&self, blade: usize) -> String {
        blade_name(&self.names, blade)
    }
}

/// The conventional name of a blade over the named vectors (see [`Basis::blade_name`]).
pub fn blade_name<S: AsRef<str>>(names: &[S], blade: usize) -> String {
    if blade == 0 {
        return "1".to_string();
    }
    let compact = names
        .iter()
        .all(|n| n.as_ref().len() == 2 && n.as_ref().starts_with('e'));
    let mut s = String::new();
    if compact {
        s.push('e');
    }
    for (i, n) in names.iter().enumerate() {
        if blade & (1 << i) != 0 {
            if compact {
                s.push_str(&n.as_ref()[1..]);
            } else {
                s.push_str(n.as_ref());
            }
        }
    }
    s
}

fn check_names(names: &[&str]) -> Result<(), BasisError> {
    for (i, n) in names.iter().enumerate() {
        if names[..i].contains(n) {
            return Err(BasisError::DuplicateName(n.to_string()));
        }
    }
    Ok(())
}

fn sparse(dense: &[Rational]) -> SparseMv {
    dense
        .iter()
        .enumerate()
        .filter(|(_, c)| !c.is_zero())
        .map(|(k, c)| (k, *c))
        .collect()
}

fn combine(a: &SparseMv, b: &SparseMv, ca: Rational, cb: Rational) -> SparseMv {
    let mut out: Vec<(usize, Rational)> = Vec::new();
    for &(k, c) in a.iter() {
        out.push((k, c * ca));
    }
    for &(k, c) in b.iter() {
        match out.iter_mut().find(|(x, _)| *x == k) {
            Some(e) => e.1 += c * cb,
            None => out.push((k, c * cb)),
        }
    }
    out.retain(|(_, c)| !c.is_zero());
    out.sort_by_key(|(k, _)| *k);
    out
}

/// The blade `v_{i1} ∧ … ∧ v_{ik}` (rows of `matrix` for the set bits of `blade`)
/// over the basis the rows are written in.
fn outermorphism(matrix: &[Vec<Rational>], blade: usize) -> SparseMv {
    let n = matrix.len();
    let mut acc: SparseMv = vec![(0, Rational::one())];
    for (i, row) in matrix.iter().enumerate() {
        if blade & (1 << i) == 0 {
            continue;
        }
        let mut out = vec![Rational::zero(); 1 << n];
        for &(x, cx) in &acc {
            for (j, cj) in row.iter().enumerate() {
                if cj.is_zero() {
                    continue;
                }
                let (s, k) = blade::outer_product(x, 1 << j);
                if s != 0 {
                    out[k] += cx * *cj * Rational::from_integer(s as i64);
                }
            }
        }
        acc = sparse(&out);
    }
    acc
}

/// Gauss–Jordan inverse over the rationals; `None` if singular.
fn invert(m: &[Vec<Rational>]) -> Option<Vec<Vec<Rational>>> {
    let n = m.len();
    let mut a: Vec<Vec<Rational>> = m.to_vec();
    let mut inv: Vec<Vec<Rational>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    if i == j {
                        Rational::one()
                    } else {
                        Rational::zero()
                    }
                })
                .collect()
        })
        .collect();
    for col in 0..n {
        let pivot = (col..n).find(|&r| !a[r][col].is_zero())?;
        a.swap(col, pivot);
        inv.swap(col, pivot);
        let p = a[col][col];
        for j in 0..n {
            a[col][j] /= p;
            inv[col][j] /= p;
        }
        for r in 0..n {
            if r != col && !a[r][col].is_zero() {
                let f = a[r][col];
                for j in 0..n {
                    let (x, y) = (a[col][j], inv[col][j]);
                    a[r][j] -= f * x;
                    inv[r][j] -= f * y;
                }
            }
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> Rational {
        Rational::new(n, d)
    }

    fn null_basis() -> Basis {
        let (z, o, h) = (q(0, 1), q(1, 1), q(1, 2));
        Basis::with_change(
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
        .unwrap()
    }

    #[test]
    fn null_basis_metric() {
        let b = null_basis();
        assert_eq!(b.metric(0, 0), q(0, 1));
        assert_eq!(b.metric(4, 4), q(0, 1));
        assert_eq!(b.metric(0, 4), q(-1, 1));
        assert_eq!(b.metric(1, 1), q(1, 1));
        // eo ei = -1 + eo∧ei
        assert_eq!(b.geometric(1, 16), vec![(0, q(-1, 1)), (17, q(1, 1))]);
        assert_eq!(b.geometric(16, 1), vec![(0, q(-1, 1)), (17, q(-1, 1))]);
    }

    #[test]
    fn outer_agrees_with_orthonormal_route() {
        let b = null_basis();
        for x in 0..32 {
            for y in 0..32 {
                let mut via = b.geometric(x, y);
                let (gx, gy) = (blade::grade(x), blade::grade(y));
                via.retain(|(k, _)| blade::grade(*k) == gx + gy);
                assert_eq!(via, b.product(Product::Outer, x, y), "{x} ^ {y}");
            }
        }
    }

    #[test]
    fn singular_change_is_rejected() {
        let (z, o) = (q(0, 1), q(1, 1));
        let err = Basis::with_change(
            &["a", "b"],
            &[1, 1],
            &[("x", vec![o, o]), ("y", vec![o, o])],
        )
        .unwrap_err();
        assert_eq!(err, BasisError::Singular);
        let _ = z;
    }
}
