//! Versor types: for which types `>>` is generated (the closure analysis, with its
//! proof), and its code, in closed form or as two typed products.
//!
//! `>>` exists for a pair only when the type is closed under the versor type: see
//! [`closure`] for the criterion and its proof.
//!
//! # How `>>` is computed
//!
//! Three ways, all exact (for closed pairs they are equal):
//!
//! - the closed form: each output blade `Σⱼ bⱼ Qⱼ(a)`, quadratic forms in the
//!   versor's coefficients sharing their monomials `aᵢ aₗ`;
//! - two products `(a b) ã`, the second computing only `B`'s blades;
//! - the generated typed products `(a * b) * a.reverse()`, when both results are
//!   declared types holding `B` (no new code but a projection).
//!
//! Per pair, the way with the fewest multiplies plus additions is emitted, ties to
//! the least code. Measured side by side (`tests/apply_paths_timing.rs`), this
//! picks the faster way in each case timed: the closed form for the conformal motor
//! on a point (time of the products / closed form ≈ 1.03), the products for the
//! conformal motor on a line (≈ 0.84), the even versor of G(6,0,0) on a vector
//! (≈ 0.67) and on itself (≈ 0.1). The closed form costs the cube of the sizes to
//! build (`|V|² |B|` triples, all emitted as source) and is not even built past
//! [`CLOSED_FORM_LIMIT`] triples; the products cost twice `|V| |B|`.
//! `#[versor(closed_form = [Point, Line])]` overrides the choice: exactly the listed
//! types get the closed form, every other closed type the cheaper of the products.
//! `#[versor(apply = [Point, Line])]` generates `>>` for the listed types only (each
//! must be closed), to keep the expansion of a large algebra small.

mod closure;

pub use closure::{describe, leak};

use super::{negated, q, Expander, Out, Polys};
use crate::model::TypeModel;
use crate::poly::Poly;
use ga_core::{blade, Product};
use std::collections::BTreeMap;
use std::fmt::Write;
use syn::{Attribute, Ident};

/// Above this many `(aᵢ, bⱼ, aₗ)` triples the closed form is not built (its source
/// grows as this count); `>>` is then the two typed products.
pub const CLOSED_FORM_LIMIT: usize = 1 << 14;

/// The options of `#[versor(...)]`.
#[derive(Default)]
pub struct VersorAttr {
    /// `closed_form = [A, B]`: the types whose `>>` is emitted in closed form.
    pub closed_form: Option<Vec<Ident>>,
    /// `apply = [A, B]`: the only types to generate `>>` for.
    pub apply: Option<Vec<Ident>>,
}

/// Reads the `#[versor]` attribute: `#[versor]`, or with options
/// `#[versor(closed_form = [A, B], apply = [A, B, C])]`.
pub fn parse_versor_attr(attr: &Attribute) -> syn::Result<VersorAttr> {
    let mut out = VersorAttr::default();
    if attr.meta.require_path_only().is_ok() {
        return Ok(out);
    }
    attr.parse_nested_meta(|meta| {
        let slot = if meta.path.is_ident("closed_form") {
            &mut out.closed_form
        } else if meta.path.is_ident("apply") {
            &mut out.apply
        } else {
            return Err(meta.error(
                "expected `closed_form = [Type, …]` (the types whose `>>` is in closed form) or `apply = [Type, …]` (the only types to generate `>>` for)",
            ));
        };
        let value = meta.value()?;
        let content;
        syn::bracketed!(content in value);
        let names =
            syn::punctuated::Punctuated::<Ident, syn::Token![,]>::parse_terminated(&content)?;
        if slot.is_some() {
            return Err(meta.error("this option is given twice"));
        }
        *slot = Some(names.into_iter().collect());
        Ok(())
    })?;
    Ok(out)
}

/// Checks a versor type's `closed_form = [...]` and `apply = [...]` lists: each name a
/// declared type closed under the versor type's action.
pub fn check_overrides(basis: &ga_core::Basis, types: &[TypeModel]) -> syn::Result<()> {
    let product = |a: usize, b: usize| basis.geometric(a, b);
    for v in types {
        for name in v.closed_form.iter().chain(&v.apply_to).flatten() {
            let Some(b) = types.iter().find(|t| t.name == *name) else {
                return Err(syn::Error::new(
                    name.span(),
                    format!("`{name}` is not a declared type"),
                ));
            };
            if let Some(l) = leak(&product, v, b) {
                return Err(syn::Error::new(
                    name.span(),
                    format!(
                        "`{}` is not closed under the versors of `{}` ({}): it has no `>>`, in closed form or not",
                        b.name,
                        v.name,
                        describe(basis, &l)
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The arithmetic of a generated function.
#[derive(Clone, Copy, Debug, Default)]
pub struct Cost {
    pub mults: usize,
    pub adds: usize,
}

impl Cost {
    /// The cost of evaluating these polynomials (as [`Poly::emit`] writes them).
    fn of<'p>(polys: impl IntoIterator<Item = &'p Poly>) -> Cost {
        polys.into_iter().fold(Cost::default(), |c, p| Cost {
            mults: c.mults + p.multiplies(),
            adds: c.adds + p.terms.len().saturating_sub(1),
        })
    }

    fn plus(self, o: Cost) -> Cost {
        Cost {
            mults: self.mults + o.mults,
            adds: self.adds + o.adds,
        }
    }

    /// Multiplies and additions: what the choice of `>>`'s code minimises.
    fn ops(self) -> usize {
        self.mults + self.adds
    }
}

impl<'m> Expander<'m> {
    /// Everything a versor type `vi` gets besides its methods: `Apply<B>` for each
    /// closed type `B` (closed form or two products), the `>>` operator over `Apply`,
    /// and the list of the types it applies to.
    pub(super) fn versor_items(&mut self, vi: usize) {
        let k = self.k.clone();
        let v = self.ty(vi);
        let vn = v.name.to_string();
        let basis = &self.m.basis;
        let mut applies = Vec::new();
        let mut refused = Vec::new();
        for bi in 0..self.m.types.len() {
            let b = self.ty(bi);
            if let Some(only) = &v.apply_to {
                if !only.contains(&b.name) {
                    continue;
                }
            }
            let product = |x: usize, y: usize| self.product(Product::Geometric, x, y);
            match leak(&product, v, b) {
                Some(l) => refused.push(format!("`{}` ({})", b.name, describe(basis, &l))),
                None => {
                    applies.push(format!("{:?}", b.name.to_string()));
                    self.apply(vi, bi);
                }
            }
        }
        let refused = if refused.is_empty() {
            String::new()
        } else {
            format!(
                "\n///\n/// Not closed, so without `>>` (use `sandwich`): {}.",
                refused.join("; ")
            )
        };
        let _ = write!(
            self.code,
            r#"
/// `a >> b`: [`{k}::Apply`], generated for the types `b` that every versor of this type maps into itself.
impl<T, B> ::core::ops::Shr<B> for {vn}<T> where {vn}<T>: {k}::Apply<B> {{
    type Output = B;
    #[inline]
    fn shr(self, b: B) -> B {{ {k}::Apply::apply(self, b) }}
}}
impl<T> {vn}<T> {{
    /// The types `>>` applies this versor type to: those mapped into themselves by
    /// each of its versors (see the `ga` crate docs). `sandwich` takes any type.{refused}
    pub const APPLIES_TO: &'static [&'static str] = &[{list}];
}}
"#,
            list = applies.join(", ")
        );
    }

    /// `Apply<B>` for the versor type `ai` and a type `bi` closed under it.
    fn apply(&mut self, ai: usize, bi: usize) {
        let k = self.k.clone();
        let (a, b) = (self.ty(ai), self.ty(bi));
        let forced = a.closed_form.as_ref().map(|list| list.contains(&b.name));
        let triples = a.blades.len() * a.blades.len() * b.blades.len();
        // (how, body, cost, rank): the fewest operations, ties to the least code.
        let mut ways: Vec<(&str, String, Cost, u8)> = Vec::new();
        if forced != Some(true) {
            if let Some((s, c)) = self.delegated(ai, bi) {
                ways.push(("two typed products", s, c, 0));
            }
            let (s, c) = self.two_products(ai, bi);
            ways.push(("two products", s, c, 2));
        }
        if forced == Some(true) || (forced.is_none() && triples <= CLOSED_FORM_LIMIT) {
            let (s, c) = self.closed_form(ai, bi);
            ways.push(("closed form", s, c, 1));
        }
        ways.sort_by_key(|w| (w.2.ops(), w.3));
        let Some((how, body, cost, _)) = ways.into_iter().next() else {
            return;
        };
        let (mults, adds) = (cost.mults, cost.adds);
        let (an, bn) = (a.name.to_string(), b.name.to_string());
        self.stats
            .multiplies
            .insert(format!("{an} apply {bn}"), mults);
        let _ = writeln!(
            self.code,
            "/// `a b ã` ({how}, {mults} multiplies, {adds} additions): `{bn}` is closed under the versors of `{an}`.\n\
             impl<T: {k}::Scalar> {k}::Apply<{bn}<T>> for {an}<T> {{ #[inline] #[allow(unused_variables)] fn apply(self, b: {bn}<T>) -> {bn}<T> {{ let a = self; {body} }} }}"
        );
    }

    /// `>>` in closed form: each output blade `Σⱼ bⱼ Qⱼ(a)` with the quadratic
    /// monomials of `a` shared. Returns the body and its multiply count.
    fn closed_form(&self, ai: usize, bi: usize) -> (String, Cost) {
        let (a, b) = (self.ty(ai), self.ty(bi));
        // out[k] = Σ_j b_j Σ_{i,l} c a_i a_l
        let mut full: BTreeMap<usize, BTreeMap<usize, Poly>> = BTreeMap::new(); // k -> j -> poly in (i,l)
        for (x, bx) in a.blades.iter().enumerate() {
            for (y, by) in b.blades.iter().enumerate() {
                let xy = self.product(Product::Geometric, bx.mask, by.mask);
                for (l, bl) in a.blades.iter().enumerate() {
                    let rs = blade::reverse_sign(blade::grade(bl.mask));
                    let sign = q((bx.sign * by.sign * bl.sign * rs) as i64);
                    for &(m1, c1) in &xy {
                        for (kk, c2) in self.product(Product::Geometric, m1, bl.mask) {
                            if !b.masks.contains(&kk) {
                                continue;
                            }
                            full.entry(kk)
                                .or_default()
                                .entry(y)
                                .or_default()
                                .add(vec![x as u16, l as u16], c1 * c2 * sign);
                        }
                    }
                }
            }
        }
        for by_j in full.values_mut() {
            by_j.retain(|_, p| !p.is_zero());
        }
        full.retain(|_, m| !m.is_empty());
        // Shared quadratic monomials of `a`.
        let mut monos: BTreeMap<Vec<u16>, usize> = BTreeMap::new();
        for by_j in full.values() {
            for p in by_j.values() {
                for m in p.terms.keys() {
                    let len = monos.len();
                    monos.entry(m.clone()).or_insert(len);
                }
            }
        }
        let avars = self.vars("a", a);
        let mono_lets: String = monos
            .iter()
            .map(|(m, id)| {
                format!(
                    "let m{id} = {} * {};",
                    avars[m[0] as usize], avars[m[1] as usize]
                )
            })
            .collect();
        let mvars: Vec<String> = (0..monos.len()).map(|i| format!("m{i}")).collect();
        let bvars = self.vars("b", b);
        let mut mults = monos.len();
        let mut adds = 0;
        // Expression of output blade k: Σ_j b_j (Σ c m).
        let mut blade_expr = |kk: usize, negate: bool, mults: &mut usize| -> String {
            let Some(by_j) = full.get(&kk) else {
                return "T::zero()".to_string();
            };
            let mut parts = Vec::new();
            for (j, p) in by_j {
                let mut inner = Poly::default();
                for (m, c) in &p.terms {
                    inner.add(vec![monos[m] as u16], if negate { -*c } else { *c });
                }
                *mults += 1 + inner.multiplies();
                adds += inner.terms.len().saturating_sub(1);
                parts.push(format!("{} * ({})", bvars[*j], inner.emit(&mvars)));
            }
            adds += parts.len().saturating_sub(1);
            parts.join(" + ")
        };
        let fields: String = b
            .blades
            .iter()
            .map(|fb| {
                format!(
                    "{}: {}, ",
                    fb.field,
                    blade_expr(fb.mask, fb.sign < 0, &mut mults)
                )
            })
            .collect();
        let bn = &b.name;
        (
            format!("{mono_lets} {bn} {{ {fields} }}"),
            Cost { mults, adds },
        )
    }

    /// The symbolic geometric product of two types, as `binary` computes it (variables
    /// `x` then `y`'s coefficients, declared signs), zero blades dropped.
    fn product_polys(&self, x: &TypeModel, y: &TypeModel) -> Polys {
        let nx = x.blades.len();
        let mut p = Polys::new();
        for (i, bx) in x.blades.iter().enumerate() {
            for (j, by) in y.blades.iter().enumerate() {
                for (kk, c) in self.product(Product::Geometric, bx.mask, by.mask) {
                    p.entry(kk).or_default().add(
                        vec![i as u16, (nx + j) as u16],
                        c * q((bx.sign * by.sign) as i64),
                    );
                }
            }
        }
        p.retain(|_, poly| !poly.is_zero());
        p
    }

    /// `>>` through the generated geometric products, `(a * b) * ã`, when both
    /// results are declared types and the second holds `B`'s blades: no new code
    /// beyond a projection. Returns the body and the multiplies of the two products.
    fn delegated(&self, ai: usize, bi: usize) -> Option<(String, Cost)> {
        if !self.m.products.contains(&Product::Geometric) {
            return None;
        }
        let (a, b) = (self.ty(ai), self.ty(bi));
        let p = self.product_polys(a, b);
        let Out::Type(pi) = self.result_type(&p) else {
            return None;
        };
        let o = self.product_polys(self.ty(pi), a);
        let Out::Type(oi) = self.result_type(&o) else {
            return None;
        };
        let ot = self.ty(oi);
        if !b.masks.is_subset(&ot.masks) {
            return None;
        }
        let cost = Cost::of(p.values().chain(o.values()));
        let fields: String = b
            .blades
            .iter()
            .map(|fb| {
                let fo = ot.blade(fb.mask).expect("a blade of the product's type");
                let sign = if fo.sign == fb.sign { "" } else { "-" };
                format!("{}: {sign}o.{}, ", fb.field, fo.field)
            })
            .collect();
        let k = &self.k;
        let bn = &b.name;
        Some((
            format!(
                "let p = {k}::Geometric::geometric(a, b); let o = {k}::Geometric::geometric(p, a.reverse()); {bn} {{ {fields} }}"
            ),
            cost,
        ))
    }

    /// `>>` as two typed products: `p = a b` (every blade), then `B`'s blades of `p ã`.
    /// Returns the body and its multiply count.
    fn two_products(&self, ai: usize, bi: usize) -> (String, Cost) {
        let (a, b) = (self.ty(ai), self.ty(bi));
        let p = self.product_polys(a, b);
        let mut vars = self.vars("a", a);
        vars.extend(self.vars("b", b));
        let mut cost = Cost::of(p.values());
        let mut lets = String::new();
        for (i, poly) in p.values().enumerate() {
            let _ = write!(lets, "let p{i} = {};", poly.emit(&vars));
        }
        let np = p.len();
        let mut out = Polys::new();
        for (i, &pm) in p.keys().enumerate() {
            for (l, bl) in a.blades.iter().enumerate() {
                let rs = blade::reverse_sign(blade::grade(bl.mask));
                for (kk, c) in self.product(Product::Geometric, pm, bl.mask) {
                    if b.masks.contains(&kk) {
                        out.entry(kk).or_default().add(
                            vec![i as u16, (np + l) as u16],
                            c * q((bl.sign * rs) as i64),
                        );
                    }
                }
            }
        }
        let mut vars2: Vec<String> = (0..np).map(|i| format!("p{i}")).collect();
        vars2.extend(self.vars("a", a));
        let fields: String = b
            .blades
            .iter()
            .map(|fb| {
                let poly = out.get(&fb.mask).cloned().unwrap_or_default();
                let poly = if fb.sign < 0 { negated(&poly) } else { poly };
                cost = cost.plus(Cost::of([&poly]));
                format!("{}: {}, ", fb.field, poly.emit(&vars2))
            })
            .collect();
        let bn = &b.name;
        (format!("{lets} {bn} {{ {fields} }}"), cost)
    }
}
