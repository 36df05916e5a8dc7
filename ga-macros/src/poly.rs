//! Exact polynomials over the coefficients of typed values: the symbolic form of a
//! product, from which the result type (its non-zero blades) and the generated
//! arithmetic are read.

use ga_core::basis::Rational;
use num_traits::{One, Signed, Zero};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;

/// A polynomial with rational coefficients; a monomial is a sorted list of variable
/// indices (scalars commute).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Poly {
    pub terms: BTreeMap<Vec<u16>, Rational>,
}

impl Poly {
    /// Adds `c · Π vars`.
    pub fn add(&mut self, mut mono: Vec<u16>, c: Rational) {
        if c.is_zero() {
            return;
        }
        mono.sort_unstable();
        let vanished = {
            let e = self
                .terms
                .entry(mono.clone())
                .or_insert_with(Rational::zero);
            *e += c;
            e.is_zero()
        };
        if vanished {
            self.terms.remove(&mono);
        }
    }

    /// The product of two polynomials.
    pub fn mul(&self, other: &Poly) -> Poly {
        let mut out = Poly::default();
        for (m1, c1) in &self.terms {
            for (m2, c2) in &other.terms {
                let mut m = m1.clone();
                m.extend_from_slice(m2);
                out.add(m, *c1 * *c2);
            }
        }
        out
    }

    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The number of multiplications the emitted expression performs.
    pub fn multiplies(&self) -> usize {
        let mut by_magnitude: BTreeMap<Rational, usize> = BTreeMap::new();
        let mut n = 0;
        for (mono, c) in &self.terms {
            n += mono.len().saturating_sub(1);
            *by_magnitude.entry(c.abs()).or_default() += 1;
        }
        n + by_magnitude.keys().filter(|m| !m.is_one()).count()
    }

    /// Rust source for the polynomial, naming variable `i` as `vars[i]`, with terms of
    /// equal coefficient magnitude grouped (`k * (x + y − z)`), each group in monomial
    /// order. `T` is the scalar type.
    pub fn emit(&self, vars: &[String]) -> String {
        self.emit_terms(vars, None)
    }

    /// [`Poly::emit`] for a product `a ∘ b` whose variables `0..na` are `a`'s fields and
    /// the rest `b`'s, with every sum an addition: a term `−aᵢ bⱼ` is emitted as
    /// `aᵢ * nbⱼ`, `nbⱼ` naming `0 − bⱼ`, and `j` is added to `negated` (the caller binds
    /// the names; [`negated_name`]). See `expand::construct_product` for why.
    pub fn emit_product(&self, vars: &[String], na: usize, negated: &mut BTreeSet<u16>) -> String {
        self.emit_terms(vars, Some((na, negated)))
    }

    fn emit_terms(
        &self,
        vars: &[String],
        mut product: Option<(usize, &mut BTreeSet<u16>)>,
    ) -> String {
        if self.terms.is_empty() {
            return "T::zero()".to_string();
        }
        let mut groups: BTreeMap<Rational, Vec<(bool, &Vec<u16>)>> = BTreeMap::new();
        for (mono, c) in &self.terms {
            groups
                .entry(c.abs())
                .or_default()
                .push((c.is_negative(), mono));
        }
        let mut out = String::new();
        // Unit coefficients first, so the expression rarely starts with a negation.
        let mut ordered: Vec<_> = groups.iter().collect();
        ordered.sort_by_key(|(m, _)| !m.is_one());
        for (gi, (magnitude, terms)) in ordered.iter().enumerate() {
            let mut sum = String::new();
            for (ti, (neg, mono)) in terms.iter().enumerate() {
                let sep = if ti == 0 { "" } else { " + " };
                match (&mut product, neg, mono.as_slice()) {
                    (Some((na, negated)), true, &[i, j])
                        if (i as usize) < *na && (j as usize) >= *na =>
                    {
                        negated.insert(j);
                        let _ = write!(
                            sum,
                            "{sep}{} * {}",
                            vars[i as usize],
                            negated_name(&vars[j as usize])
                        );
                    }
                    (_, false, _) => {
                        let _ = write!(sum, "{sep}{}", monomial(mono, vars));
                    }
                    (_, true, _) => {
                        let sep = if ti == 0 { "-" } else { " - " };
                        let _ = write!(sum, "{sep}{}", monomial(mono, vars));
                    }
                }
            }
            if gi > 0 {
                out.push_str(" + ");
            }
            if magnitude.is_one() {
                out.push_str(&sum);
            } else {
                let _ = write!(
                    out,
                    "T::from_ratio({}, {}) * ({sum})",
                    magnitude.numer(),
                    magnitude.denom()
                );
            }
        }
        out
    }
}

/// The name bound to `0 − v` for the variable spelled `v` (`b.e23` → `nb_e23`).
pub fn negated_name(v: &str) -> String {
    format!("n{}", v.replace('.', "_"))
}

fn monomial(mono: &[u16], vars: &[String]) -> String {
    if mono.is_empty() {
        return "T::one()".to_string();
    }
    mono.iter()
        .map(|&v| vars[v as usize].as_str())
        .collect::<Vec<_>>()
        .join(" * ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Hamilton product `(w, x, y, z)`: `a` is variables 0..4, `b` 4..8.
    fn quaternion() -> Vec<Poly> {
        let rows: [[(i64, u16, u16); 4]; 4] = [
            [(1, 0, 0), (-1, 1, 1), (-1, 2, 2), (-1, 3, 3)],
            [(1, 0, 1), (1, 1, 0), (1, 2, 3), (-1, 3, 2)],
            [(1, 0, 2), (-1, 1, 3), (1, 2, 0), (1, 3, 1)],
            [(1, 0, 3), (1, 1, 2), (-1, 2, 1), (1, 3, 0)],
        ];
        rows.iter()
            .map(|r| {
                let mut p = Poly::default();
                for &(c, i, j) in r {
                    p.add(vec![i, 4 + j], Rational::from_integer(c));
                }
                p
            })
            .collect()
    }

    fn vars() -> Vec<String> {
        ["a.w", "a.x", "a.y", "a.z", "b.w", "b.x", "b.y", "b.z"]
            .map(String::from)
            .to_vec()
    }

    #[test]
    fn product_sums_are_additions_of_a_major_terms() {
        let vars = vars();
        let mut negated = BTreeSet::new();
        let rows: Vec<String> = quaternion()
            .iter()
            .map(|p| p.emit_product(&vars, 4, &mut negated))
            .collect();
        assert_eq!(rows[0], "a.w * b.w + a.x * nb_x + a.y * nb_y + a.z * nb_z");
        assert_eq!(rows[1], "a.w * b.x + a.x * b.w + a.y * b.z + a.z * nb_y");
        for r in &rows {
            assert!(!r.contains(" - ") && !r.starts_with('-'), "{r}");
            // aᵢ-major: the left factors appear in field order.
            let lefts: Vec<&str> = r.split(" + ").map(|t| &t[..3]).collect();
            assert_eq!(lefts, ["a.w", "a.x", "a.y", "a.z"], "{r}");
        }
        // Exactly the right factors that appear with a minus sign are negated.
        let names: Vec<String> = negated
            .iter()
            .map(|&j| negated_name(&vars[j as usize]))
            .collect();
        assert_eq!(names, ["nb_x", "nb_y", "nb_z"]);
    }

    #[test]
    fn non_product_terms_keep_their_signs() {
        // `a.w − a.x b.y` is not all `aᵢ bⱼ`: the degree-one term is never renamed, and the
        // plain emitter never introduces negated names.
        let vars = vars();
        let mut p = Poly::default();
        p.add(vec![0], Rational::from_integer(-1));
        p.add(vec![1, 6], Rational::from_integer(-2));
        let mut negated = BTreeSet::new();
        assert_eq!(
            p.emit_product(&vars, 4, &mut negated),
            "-a.w + T::from_ratio(2, 1) * (a.x * nb_y)"
        );
        assert_eq!(p.emit(&vars), "-a.w + T::from_ratio(2, 1) * (-a.x * b.y)");
        assert_eq!(negated.into_iter().collect::<Vec<_>>(), [6]);
    }
}
