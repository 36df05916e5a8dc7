//! Basis blades as bitmasks: grades, reordering signs, complements and the
//! orthogonal-basis product. Bit `i` set means basis vector `i` (0-based, in the
//! declared order) is a factor; factors are taken in increasing index order.

/// The grade of a basis blade: its number of factors.
#[inline]
pub const fn grade(blade: usize) -> u32 {
    blade.count_ones()
}

/// The sign `±1` picked up by reordering `e_a e_b` (each factor list increasing)
/// into one increasing list, counting a transposition for every pair out of order.
#[inline]
pub const fn reorder_sign(a: usize, b: usize) -> i32 {
    let mut a = a >> 1;
    let mut swaps = 0;
    while a != 0 {
        swaps += (a & b).count_ones();
        a >>= 1;
    }
    if swaps & 1 == 0 {
        1
    } else {
        -1
    }
}

/// The geometric product of two basis blades of an orthogonal basis whose vector
/// `i` squares to `square(i)`: returns `(sign, blade)` with `sign ∈ {−1, 0, 1}`.
#[inline]
pub fn orthogonal_product(a: usize, b: usize, square: impl Fn(usize) -> i8) -> (i32, usize) {
    let mut sign = reorder_sign(a, b);
    let mut common = a & b;
    while common != 0 {
        let i = common.trailing_zeros() as usize;
        sign *= square(i) as i32;
        common &= common - 1;
    }
    (sign, a ^ b)
}

/// The outer product of two basis blades (metric-free): `(sign, blade)`, sign 0 when
/// they share a factor.
#[inline]
pub const fn outer_product(a: usize, b: usize) -> (i32, usize) {
    if a & b != 0 {
        (0, 0)
    } else {
        (reorder_sign(a, b), a | b)
    }
}

/// The right complement `J(e_A) = s e_Ā` in a space of `dim` vectors: `(s, Ā)` with
/// `e_A ∧ J(e_A) = e_{12…n}`.
#[inline]
pub const fn right_complement(a: usize, dim: usize) -> (i32, usize) {
    let full = (1usize << dim) - 1;
    let c = full ^ a;
    (reorder_sign(a, c), c)
}

/// The inverse right complement: `J⁻¹(e_B) = (s, A)` with `J(s e_A) = e_B`.
#[inline]
pub const fn inverse_right_complement(b: usize, dim: usize) -> (i32, usize) {
    let full = (1usize << dim) - 1;
    let a = full ^ b;
    (reorder_sign(a, b), a)
}

/// `(−1)^{k(k−1)/2}`: the sign the reverse gives a grade-`k` blade.
#[inline]
pub const fn reverse_sign(k: u32) -> i32 {
    if (k / 2) % 2 == 0 {
        1
    } else {
        -1
    }
}

/// `(−1)^k`: the sign the grade involution gives a grade-`k` blade.
#[inline]
pub const fn involute_sign(k: u32) -> i32 {
    if k % 2 == 0 {
        1
    } else {
        -1
    }
}

/// The sign the Clifford conjugate (reverse ∘ involute) gives a grade-`k` blade.
#[inline]
pub const fn conjugate_sign(k: u32) -> i32 {
    reverse_sign(k) * involute_sign(k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reorder_examples() {
        // e2 e1 = -e12
        assert_eq!(reorder_sign(0b10, 0b01), -1);
        assert_eq!(reorder_sign(0b01, 0b10), 1);
        // e23 e1 = e1 e23 (two swaps)
        assert_eq!(reorder_sign(0b110, 0b001), 1);
    }

    #[test]
    fn complement_wedges_to_pseudoscalar() {
        for dim in 1..6 {
            for a in 0..(1usize << dim) {
                let (s, c) = right_complement(a, dim);
                let (w, blade) = outer_product(a, c);
                assert_eq!(blade, (1 << dim) - 1);
                assert_eq!(s * w, 1);
                let (si, back) = inverse_right_complement(c, dim);
                assert_eq!(back, a);
                assert_eq!(si * s, 1);
            }
        }
    }
}
