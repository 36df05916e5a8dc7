//! The dense multivector: every blade stored, products by table. The baseline the
//! typed code is measured and checked against.

use crate::blade;
use crate::ops::{Product, Unary};
use crate::scalar::Scalar;
use core::fmt;
use core::marker::PhantomData;
use core::ops::{Add, BitAnd, BitOr, BitXor, Index, IndexMut, Mul, Neg, Not, Sub};

/// A term of a packed geometric-product table: `e_a e_b ∋ (num/den) e_k`.
///
/// Packed as `a | b << 10 | k << 20 | (num as i16) << 32 | den << 48` so tables can be
/// `const` data (see [`pack_term`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Term {
    /// Left blade.
    pub a: usize,
    /// Right blade.
    pub b: usize,
    /// Result blade.
    pub k: usize,
    /// Numerator of the coefficient.
    pub num: i64,
    /// Denominator of the coefficient (positive).
    pub den: i64,
}

/// Packs a table term; `None` if it does not fit (blades ≥ 1024, |num| ≥ 2¹⁵, den ≥ 2¹⁶).
pub const fn pack_term(a: usize, b: usize, k: usize, num: i64, den: i64) -> Option<u64> {
    if a >= 1024 || b >= 1024 || k >= 1024 || num < i16::MIN as i64 || num > i16::MAX as i64 {
        return None;
    }
    if den <= 0 || den > u16::MAX as i64 {
        return None;
    }
    Some(
        a as u64
            | (b as u64) << 10
            | (k as u64) << 20
            | ((num as i16 as u16) as u64) << 32
            | (den as u64) << 48,
    )
}

/// Unpacks a table term.
#[inline]
pub const fn unpack_term(t: u64) -> Term {
    Term {
        a: (t & 1023) as usize,
        b: ((t >> 10) & 1023) as usize,
        k: ((t >> 20) & 1023) as usize,
        num: ((t >> 32) as u16) as i16 as i64,
        den: (t >> 48) as i64,
    }
}

/// An algebra known at compile time: its dimension and how basis blades multiply.
///
/// Implemented by [`Signature`] for the default basis of `G(p, q, r)` and by the
/// marker type every `algebra!` invocation generates.
pub trait Algebra: Copy + Default + fmt::Debug + PartialEq + Send + Sync + 'static {
    /// The number of basis vectors.
    const DIM: usize;
    /// The packed geometric-product table of a non-orthogonal basis; `None` when the
    /// basis is orthogonal and [`square`](Self::square) describes it.
    const TABLE: Option<&'static [u64]> = None;
    /// The square of basis vector `i` (orthogonal bases).
    fn square(i: usize) -> i8;
    /// The name of basis vector `i`.
    fn name(i: usize) -> &'static str;
}

const DEFAULT_NAMES: [&str; 16] = [
    "e1", "e2", "e3", "e4", "e5", "e6", "e7", "e8", "e9", "eA", "eB", "eC", "eD", "eE", "eF", "eG",
];

/// The default orthonormal basis of `G(P, Q, R)`: `e1 … en`, `P` squaring to +1,
/// then `Q` to −1, then `R` to 0.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Signature<const P: usize, const Q: usize, const R: usize>;

impl<const P: usize, const Q: usize, const R: usize> Algebra for Signature<P, Q, R> {
    const DIM: usize = P + Q + R;
    #[inline]
    fn square(i: usize) -> i8 {
        if i < P {
            1
        } else if i < P + Q {
            -1
        } else {
            0
        }
    }
    fn name(i: usize) -> &'static str {
        DEFAULT_NAMES.get(i).copied().unwrap_or("e?")
    }
}

/// Calls `f(a, b, k, num, den)` for every non-zero term of the geometric product table
/// of algebra `A`.
#[inline(always)]
pub fn for_each_term<A: Algebra>(mut f: impl FnMut(usize, usize, usize, i64, i64)) {
    match A::TABLE {
        Some(table) => {
            for &t in table {
                let t = unpack_term(t);
                f(t.a, t.b, t.k, t.num, t.den);
            }
        }
        None => {
            let size = 1usize << A::DIM;
            for a in 0..size {
                for b in 0..size {
                    let (s, k) = blade::orthogonal_product(a, b, A::square);
                    if s != 0 {
                        f(a, b, k, s as i64, 1);
                    }
                }
            }
        }
    }
}

/// A dense multivector of algebra `A`: all `N = 2ⁿ` coefficients, indexed by blade
/// bitmask (bit `i` ⇔ basis vector `i`, factors in increasing order).
///
/// `N` must equal `2^A::DIM`; a mismatch is a compile-time error when the type is used.
///
/// ```
/// use ga_core::{Multivector, Signature};
/// type G3 = Multivector<f64, Signature<3, 0, 0>, 8>;
/// let e1 = G3::basis_blade(0b001);
/// let e2 = G3::basis_blade(0b010);
/// let e12 = e1 * e2;
/// assert_eq!(e12[0b011], 1.0);
/// assert_eq!((e12 * e12)[0], -1.0);
/// ```
#[derive(Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct Multivector<T, A, const N: usize> {
    /// The coefficients, indexed by blade bitmask.
    pub coeffs: [T; N],
    algebra: PhantomData<A>,
}

impl<T: Scalar, A: Algebra, const N: usize> Multivector<T, A, N> {
    const SIZE_MATCHES: () = assert!(N == 1 << A::DIM, "N must be 2^DIM of the algebra");

    /// The multivector with these coefficients.
    #[inline]
    pub fn from_coeffs(coeffs: [T; N]) -> Self {
        #[allow(clippy::let_unit_value)]
        let () = Self::SIZE_MATCHES;
        Multivector {
            coeffs,
            algebra: PhantomData,
        }
    }

    /// Zero.
    #[inline]
    pub fn zero() -> Self {
        Self::from_coeffs([T::zero(); N])
    }

    /// The scalar `s`.
    #[inline]
    pub fn scalar(s: T) -> Self {
        let mut m = Self::zero();
        m.coeffs[0] = s;
        m
    }

    /// The basis blade with this bitmask.
    #[inline]
    pub fn basis_blade(blade: usize) -> Self {
        let mut m = Self::zero();
        m.coeffs[blade] = T::one();
        m
    }

    /// Any product of the spec.
    #[inline]
    pub fn product(&self, op: Product, rhs: &Self) -> Self {
        let mut out = Self::zero();
        match op {
            Product::Commutator => {
                let ab = self.product(Product::Geometric, rhs);
                let ba = rhs.product(Product::Geometric, self);
                let two = T::one() + T::one();
                for k in 0..N {
                    out.coeffs[k] = (ab.coeffs[k] - ba.coeffs[k]) / two;
                }
            }
            Product::Regressive => {
                let a = self.unary(Unary::RightComplement);
                let b = rhs.unary(Unary::RightComplement);
                let w = a.product(Product::Outer, &b);
                for (k, c) in w.coeffs.iter().enumerate() {
                    let (s, j) = blade::inverse_right_complement(k, A::DIM);
                    out.coeffs[j] = if s > 0 { *c } else { -*c };
                }
            }
            Product::Outer => {
                for a in 0..N {
                    for b in 0..N {
                        let (s, k) = blade::outer_product(a, b);
                        if s != 0 {
                            accumulate(
                                &mut out.coeffs[k],
                                self.coeffs[a] * rhs.coeffs[b],
                                s as i64,
                                1,
                            );
                        }
                    }
                }
            }
            _ => for_each_term::<A>(|a, b, k, num, den| {
                if op.keeps(blade::grade(a), blade::grade(b), blade::grade(k)) == Some(true) {
                    accumulate(&mut out.coeffs[k], self.coeffs[a] * rhs.coeffs[b], num, den);
                }
            }),
        }
        out
    }

    /// Any unary operation of the spec.
    #[inline]
    pub fn unary(&self, op: Unary) -> Self {
        let mut out = Self::zero();
        for (k, &c) in self.coeffs.iter().enumerate() {
            let g = blade::grade(k);
            let (s, j) = match op {
                Unary::Reverse => (blade::reverse_sign(g), k),
                Unary::Involute => (blade::involute_sign(g), k),
                Unary::Conjugate => (blade::conjugate_sign(g), k),
                Unary::RightComplement => blade::right_complement(k, A::DIM),
            };
            out.coeffs[j] = if s > 0 { c } else { -c };
        }
        out
    }

    /// The geometric product.
    #[inline]
    pub fn geometric(&self, rhs: &Self) -> Self {
        self.product(Product::Geometric, rhs)
    }

    /// The reverse `ã`.
    #[inline]
    pub fn reverse(&self) -> Self {
        self.unary(Unary::Reverse)
    }

    /// The sandwich `a b ã`.
    #[inline]
    pub fn sandwich(&self, b: &Self) -> Self {
        self.geometric(b).geometric(&self.reverse())
    }

    /// The grade-`k` part.
    #[inline]
    pub fn grade(&self, k: u32) -> Self {
        let mut out = *self;
        for (j, c) in out.coeffs.iter_mut().enumerate() {
            if blade::grade(j) != k {
                *c = T::zero();
            }
        }
        out
    }

    /// `⟨a ã⟩_0`.
    #[inline]
    pub fn norm_squared(&self) -> T {
        self.product(Product::Scalar, &self.reverse()).coeffs[0]
    }

    /// The inverse of a versor, `ã / ⟨a ã⟩₀`; `None` when `⟨a ã⟩₀` is zero. For a
    /// versor `a ã` is that scalar (up to rounding); for other values the result is not
    /// an inverse.
    pub fn versor_inverse(&self) -> Option<Self> {
        let r = self.reverse();
        let s = self.product(Product::Scalar, &r).coeffs[0];
        if s == T::zero() {
            return None;
        }
        Some(r.scale(T::one() / s))
    }

    /// Multiplication by a scalar.
    #[inline]
    pub fn scale(&self, s: T) -> Self {
        let mut out = *self;
        for c in out.coeffs.iter_mut() {
            *c = *c * s;
        }
        out
    }
}

#[inline(always)]
fn accumulate<T: Scalar>(out: &mut T, x: T, num: i64, den: i64) {
    *out = match (num, den) {
        (1, 1) => *out + x,
        (-1, 1) => *out - x,
        _ => *out + x * T::from_ratio(num, den),
    };
}

impl<T: Scalar, A: Algebra, const N: usize> Default for Multivector<T, A, N> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<T, A, const N: usize> Index<usize> for Multivector<T, A, N> {
    type Output = T;
    fn index(&self, i: usize) -> &T {
        &self.coeffs[i]
    }
}

impl<T, A, const N: usize> IndexMut<usize> for Multivector<T, A, N> {
    fn index_mut(&mut self, i: usize) -> &mut T {
        &mut self.coeffs[i]
    }
}

impl<T: fmt::Debug, A: Algebra, const N: usize> fmt::Debug for Multivector<T, A, N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Multivector")
            .field("coeffs", &&self.coeffs[..])
            .finish()
    }
}

impl<T: Scalar + fmt::Display + PartialOrd, A: Algebra, const N: usize> fmt::Display
    for Multivector<T, A, N>
{
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut names: [&str; 16] = [""; 16];
        for (i, n) in names.iter_mut().enumerate().take(A::DIM.min(16)) {
            *n = A::name(i);
        }
        write_terms(
            f,
            self.coeffs.iter().enumerate().map(|(k, c)| {
                (
                    *c,
                    (k != 0).then_some(BladeName(&names[..A::DIM.min(16)], k)),
                )
            }),
        )
    }
}

/// The display name of a blade over a list of vector names (see
/// [`crate::basis::blade_name`]), without allocation.
#[derive(Clone, Copy)]
pub struct BladeName<'a>(pub &'a [&'a str], pub usize);

impl fmt::Display for BladeName<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let compact = self.0.iter().all(|n| n.len() == 2 && n.starts_with('e'));
        if compact {
            f.write_str("e")?;
        }
        for (i, n) in self.0.iter().enumerate() {
            if self.1 & (1 << i) != 0 {
                f.write_str(if compact { &n[1..] } else { n })?;
            }
        }
        Ok(())
    }
}

/// Writes `c₀ + c₁ b₁ − c₂ b₂ …` skipping zero terms (`0` if all are zero); a term
/// without a blade (`None`) is the scalar. Used by generated `Display` impls.
pub fn write_terms<T, B>(
    f: &mut fmt::Formatter<'_>,
    terms: impl Iterator<Item = (T, Option<B>)>,
) -> fmt::Result
where
    T: Scalar + fmt::Display + PartialOrd,
    B: fmt::Display,
{
    let mut first = true;
    for (c, blade) in terms {
        if c == T::zero() {
            continue;
        }
        let negative = c < T::zero();
        let magnitude = if negative { -c } else { c };
        if first {
            if negative {
                f.write_str("-")?;
            }
        } else {
            f.write_str(if negative { " - " } else { " + " })?;
        }
        first = false;
        match blade {
            None => write!(f, "{magnitude}")?,
            Some(b) if magnitude == T::one() => write!(f, "{b}")?,
            Some(b) => write!(f, "{magnitude}{b}")?,
        }
    }
    if first {
        f.write_str("0")?;
    }
    Ok(())
}

macro_rules! dense_binary_op {
    ($trait:ident, $method:ident, $product:expr) => {
        impl<T: Scalar, A: Algebra, const N: usize> $trait for Multivector<T, A, N> {
            type Output = Self;
            #[inline]
            fn $method(self, rhs: Self) -> Self {
                self.product($product, &rhs)
            }
        }
    };
}

dense_binary_op!(Mul, mul, Product::Geometric);
dense_binary_op!(BitXor, bitxor, Product::Outer);
dense_binary_op!(BitOr, bitor, Product::FatDot);
dense_binary_op!(BitAnd, bitand, Product::Regressive);

macro_rules! dense_named_op {
    ($($trait:ident, $method:ident, $product:expr;)*) => {$(
        impl<T: Scalar, A: Algebra, const N: usize> crate::ops::$trait for Multivector<T, A, N> {
            type Output = Self;
            #[inline]
            fn $method(self, rhs: Self) -> Self {
                self.product($product, &rhs)
            }
        }
    )*};
}

dense_named_op! {
    Geometric, geometric, Product::Geometric;
    Outer, outer, Product::Outer;
    LeftContraction, left_contraction, Product::LeftContraction;
    RightContraction, right_contraction, Product::RightContraction;
    ScalarProduct, scalar_product, Product::Scalar;
    FatDot, fat_dot, Product::FatDot;
    Commutator, commutator, Product::Commutator;
    Regressive, regressive, Product::Regressive;
}

impl<T: Scalar, A: Algebra, const N: usize> crate::ops::Sandwich for Multivector<T, A, N> {
    type Output = Self;
    fn sandwich(self, rhs: Self) -> Self {
        Multivector::sandwich(&self, &rhs)
    }
}

impl<T: Scalar, A: Algebra, const N: usize> Not for Multivector<T, A, N> {
    type Output = Self;
    fn not(self) -> Self {
        self.unary(Unary::RightComplement)
    }
}

impl<T: Scalar, A: Algebra, const N: usize> Neg for Multivector<T, A, N> {
    type Output = Self;
    fn neg(self) -> Self {
        self.scale(-T::one())
    }
}

impl<T: Scalar, A: Algebra, const N: usize> Add for Multivector<T, A, N> {
    type Output = Self;
    fn add(mut self, rhs: Self) -> Self {
        for (a, b) in self.coeffs.iter_mut().zip(rhs.coeffs) {
            *a = *a + b;
        }
        self
    }
}

impl<T: Scalar, A: Algebra, const N: usize> Sub for Multivector<T, A, N> {
    type Output = Self;
    fn sub(mut self, rhs: Self) -> Self {
        for (a, b) in self.coeffs.iter_mut().zip(rhs.coeffs) {
            *a = *a - b;
        }
        self
    }
}

impl<T: Scalar + approx::AbsDiffEq<Epsilon = T>, A: Algebra, const N: usize> approx::AbsDiffEq
    for Multivector<T, A, N>
{
    type Epsilon = T;
    fn default_epsilon() -> T {
        T::default_epsilon()
    }
    fn abs_diff_eq(&self, other: &Self, epsilon: T) -> bool {
        self.coeffs
            .iter()
            .zip(&other.coeffs)
            .all(|(a, b)| a.abs_diff_eq(b, epsilon))
    }
}

impl<T: Scalar + approx::RelativeEq<Epsilon = T>, A: Algebra, const N: usize> approx::RelativeEq
    for Multivector<T, A, N>
{
    fn default_max_relative() -> T {
        T::default_max_relative()
    }
    fn relative_eq(&self, other: &Self, epsilon: T, max_relative: T) -> bool {
        self.coeffs
            .iter()
            .zip(&other.coeffs)
            .all(|(a, b)| a.relative_eq(b, epsilon, max_relative))
    }
}
