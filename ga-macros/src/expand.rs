//! Generating the algebra's code from its model: one struct per type, and every
//! product between every pair of types as plain arithmetic on the stored blades.

use crate::model::{Model, TypeModel};
use crate::poly::{self, Poly};
use ga_core::basis::{Rational, SparseMv};
use ga_core::blade;
use ga_core::dense::pack_term;
use ga_core::{Product, Unary};
use num_traits::One;
use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write;

mod exp_log;
pub(crate) mod simd;
mod types;
pub(crate) mod versor;

/// Where a result goes: a declared type or the dense multivector.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Out {
    Type(usize),
    Dense,
}

/// Counts gathered while expanding (reported by the size test and the README).
#[derive(Default, Debug)]
pub struct Stats {
    /// Multiplications per generated function, keyed by `"Lhs op Rhs"`.
    pub multiplies: BTreeMap<String, usize>,
}

pub struct Expander<'m> {
    m: &'m Model,
    k: String,
    code: String,
    memo: RefCell<HashMap<(u8, usize, usize), SparseMv>>,
    pub stats: Stats,
    /// The `#[simd]` kernels for x86_64 and for aarch64 (see [`simd`]).
    simd_x86: String,
    simd_neon: String,
}

type Polys = BTreeMap<usize, Poly>;

fn op_code(op: Product) -> u8 {
    op as u8
}

fn trait_and_method(op: Product) -> (&'static str, &'static str) {
    match op {
        Product::Geometric => ("Geometric", "geometric"),
        Product::Outer => ("Outer", "outer"),
        Product::LeftContraction => ("LeftContraction", "left_contraction"),
        Product::RightContraction => ("RightContraction", "right_contraction"),
        Product::Scalar => ("ScalarProduct", "scalar_product"),
        Product::FatDot => ("FatDot", "fat_dot"),
        Product::Commutator => ("Commutator", "commutator"),
        Product::Regressive => ("Regressive", "regressive"),
    }
}

fn operator(op: Product) -> Option<(&'static str, &'static str)> {
    match op {
        Product::Geometric => Some(("Mul", "mul")),
        Product::Outer => Some(("BitXor", "bitxor")),
        Product::FatDot => Some(("BitOr", "bitor")),
        Product::Regressive => Some(("BitAnd", "bitand")),
        _ => None,
    }
}

fn q(n: i64) -> Rational {
    Rational::from_integer(n)
}

fn negated(p: &Poly) -> Poly {
    let mut out = Poly::default();
    for (m, c) in &p.terms {
        out.add(m.clone(), -*c);
    }
    out
}

impl<'m> Expander<'m> {
    pub fn new(m: &'m Model) -> Self {
        Expander {
            k: m.krate.to_string().replace(' ', ""),
            m,
            code: String::new(),
            memo: RefCell::new(HashMap::new()),
            stats: Stats::default(),
            simd_x86: String::new(),
            simd_neon: String::new(),
        }
    }

    fn product(&self, op: Product, a: usize, b: usize) -> SparseMv {
        self.memo
            .borrow_mut()
            .entry((op_code(op), a, b))
            .or_insert_with(|| self.m.basis.product(op, a, b))
            .clone()
    }

    fn ty(&self, i: usize) -> &'m TypeModel {
        &self.m.types[i]
    }

    fn out_name(&self, out: Out) -> String {
        match out {
            Out::Type(i) => format!("{}<T>", self.ty(i).name),
            Out::Dense => "Dense<T>".to_string(),
        }
    }

    fn result_type(&self, polys: &Polys) -> Out {
        let masks: BTreeSet<usize> = polys
            .iter()
            .filter(|(_, p)| !p.is_zero())
            .map(|(k, _)| *k)
            .collect();
        match self.m.smallest_type(&masks) {
            Some(i) => Out::Type(i),
            None => Out::Dense,
        }
    }

    /// An expression building `out` from canonical-blade polynomials.
    fn construct(&self, out: Out, polys: &Polys, vars: &[String]) -> String {
        let _k = &self.k;
        match out {
            Out::Type(i) => {
                let t = self.ty(i);
                let mut s = format!("{} {{ ", t.name);
                for b in &t.blades {
                    let p = polys.get(&b.mask).cloned().unwrap_or_default();
                    let p = if b.sign < 0 { negated(&p) } else { p };
                    let _ = write!(s, "{}: {}, ", b.field, p.emit(vars));
                }
                s.push('}');
                s
            }
            Out::Dense => {
                let mut s = "{ let mut d = Dense::<T>::zero(); ".to_string();
                for (mask, p) in polys {
                    if !p.is_zero() {
                        let _ = write!(s, "d.coeffs[{mask}] = {}; ", p.emit(vars));
                    }
                }
                s.push_str("d }");
                s
            }
        }
    }

    /// [`Self::construct`] for a product `a ∘ b` whose left factor has `na` fields, in
    /// the form LLVM's SLP vectoriser packs best (measured against hand-written
    /// quaternion and dual-quaternion products in `benches/results/macro_f32.md`):
    ///
    /// - every sum is an addition, a term `−aᵢ bⱼ` being `aᵢ · (0 − bⱼ)`. Neighbouring
    ///   output fields mix signs at the same position of their sums; with `fsub` there,
    ///   the vectoriser computes both an add and a subtract and blends them (two shuffles
    ///   under SSE2), while `0 − bⱼ` is computed once per field of `b`, shared by every
    ///   output, and folds into the shuffle of `b` that position needs anyway. `0 − x` is
    ///   not `−x` to LLVM (they differ for `x = +0`), so it is not folded back into an
    ///   `fsub`; the values differ from `−aᵢ bⱼ` at most in the sign of a zero sum.
    /// - the terms in `aᵢ`-major order, the same in every field, so that each position
    ///   multiplies one broadcast `aᵢ` by a permutation of `b`.
    fn construct_product(&self, out: Out, polys: &Polys, vars: &[String], na: usize) -> String {
        let Out::Type(i) = out else {
            return self.construct(out, polys, vars);
        };
        let t = self.ty(i);
        let mut neg_vars = BTreeSet::new();
        let mut fields = String::new();
        for b in &t.blades {
            let p = polys.get(&b.mask).cloned().unwrap_or_default();
            let p = if b.sign < 0 { negated(&p) } else { p };
            let _ = write!(
                fields,
                "{}: {}, ",
                b.field,
                p.emit_product(vars, na, &mut neg_vars)
            );
        }
        let mut s = String::new();
        for &j in &neg_vars {
            let v = &vars[j as usize];
            let _ = write!(s, "let {} = T::zero() - {v}; ", poly::negated_name(v));
        }
        let _ = write!(s, "{} {{ {fields}}}", t.name);
        s
    }

    fn vars(&self, prefix: &str, t: &TypeModel) -> Vec<String> {
        t.blades
            .iter()
            .map(|b| format!("{prefix}.{}", b.field))
            .collect()
    }

    fn multiplies(polys: &Polys) -> usize {
        polys.values().map(Poly::multiplies).sum()
    }

    pub fn expand(mut self) -> (String, Stats) {
        self.header();
        for i in 0..self.m.types.len() {
            self.type_block(i);
        }
        for a in 0..self.m.types.len() {
            for b in 0..self.m.types.len() {
                for &op in &self.m.products.clone() {
                    self.binary(op, a, b);
                }
                if self.m.sums {
                    self.sums(a, b);
                }
                self.widening(a, b);
            }
        }
        for v in 0..self.m.types.len() {
            if self.ty(v).versor {
                self.versor_items(v);
            }
        }
        let simd = self.simd_modules();
        self.code.push_str(&simd);
        let body = std::mem::take(&mut self.code);
        (body, self.stats)
    }

    fn header(&mut self) {
        let k = self.k.clone();
        let m = self.m;
        let marker = &m.marker;
        let n = m.basis.dim();
        let size = 1usize << n;
        let names: Vec<String> = m.basis.names().iter().map(|s| format!("{s:?}")).collect();
        let table = if m.basis.is_orthogonal() {
            String::new()
        } else {
            let mut words = Vec::new();
            for (a, b, kk, c) in m.basis.geometric_table() {
                match pack_term(a, b, kk, *c.numer(), *c.denom()) {
                    Some(w) => words.push(format!("{w:#x}")),
                    None => {
                        words.clear();
                        break;
                    }
                }
            }
            format!(
                "const TABLE: Option<&'static [u64]> = Some(&[{}]);",
                words.join(",")
            )
        };
        let squares: Vec<String> = if m.basis.is_orthogonal() {
            m.basis
                .orthonormal_squares()
                .iter()
                .map(|s| s.to_string())
                .collect()
        } else {
            vec!["0".into(); n]
        };
        let _ = write!(
            self.code,
            r#"
/// The algebra's marker type: implements `{k}::Algebra` for the dense multivector.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct {marker};
impl {k}::Algebra for {marker} {{
    const DIM: usize = {n};
    {table}
    #[inline]
    fn square(i: usize) -> i8 {{ [{squares}][i] }}
    fn name(i: usize) -> &'static str {{ [{names}][i] }}
}}
/// The dense multivector of this algebra: every blade stored.
pub type Dense<T = f64> = {k}::Multivector<T, {marker}, {size}>;
/// The names of the basis vectors, in declared order.
pub const BASIS: [&str; {n}] = [{names}];
"#,
            squares = squares.join(", "),
            names = names.join(", "),
        );
    }

    fn binary(&mut self, op: Product, ai: usize, bi: usize) {
        let k = self.k.clone();
        let (a, b) = (self.ty(ai), self.ty(bi));
        let na = a.blades.len();
        let mut polys = Polys::new();
        for (x, bx) in a.blades.iter().enumerate() {
            for (y, by) in b.blades.iter().enumerate() {
                for (kk, c) in self.product(op, bx.mask, by.mask) {
                    polys.entry(kk).or_default().add(
                        vec![x as u16, (na + y) as u16],
                        c * q((bx.sign * by.sign) as i64),
                    );
                }
            }
        }
        polys.retain(|_, p| !p.is_zero());
        let out = self.result_type(&polys);
        let mut vars = self.vars("a", a);
        vars.extend(self.vars("b", b));
        let body = self.construct_product(out, &polys, &vars, na);
        let dispatch = match out {
            Out::Type(oi) => self.simd_product(op, ai, bi, oi, &polys),
            Out::Dense => None,
        }
        .unwrap_or_default();
        let (tr, method) = trait_and_method(op);
        let (an, bn, on) = (a.name.to_string(), b.name.to_string(), self.out_name(out));
        self.stats
            .multiplies
            .insert(format!("{an} {method} {bn}"), Self::multiplies(&polys));
        let _ = writeln!(
            self.code,
            "impl<T: {k}::Scalar> {k}::{tr}<{bn}<T>> for {an}<T> {{ type Output = {on}; #[inline] #[allow(unused_variables)] fn {method}(self, b: {bn}<T>) -> {on} {{ let a = self; {dispatch}{body} }} }}"
        );
        if let Some((otr, ometh)) = operator(op) {
            let _ = writeln!(
                self.code,
                "impl<T: {k}::Scalar> ::core::ops::{otr}<{bn}<T>> for {an}<T> {{ type Output = {on}; #[inline] fn {ometh}(self, b: {bn}<T>) -> {on} {{ {k}::{tr}::{method}(self, b) }} }}"
            );
        }
    }

    /// `a + b` and `a − b` for the same type and for nested types (the result is the
    /// larger one); other sums go through `to_dense()`.
    fn sums(&mut self, ai: usize, bi: usize) {
        let (a, b) = (self.ty(ai), self.ty(bi));
        if !(a.masks.is_subset(&b.masks) || b.masks.is_subset(&a.masks)) {
            return;
        }
        let masks: BTreeSet<usize> = a.masks.union(&b.masks).copied().collect();
        let out = match self.m.smallest_type(&masks) {
            Some(i) => Out::Type(i),
            None => Out::Dense,
        };
        let na = a.blades.len();
        let mut vars = self.vars("a", a);
        vars.extend(self.vars("b", b));
        let k = self.k.clone();
        for (name, method, sign) in [("Add", "add", 1), ("Sub", "sub", -1)] {
            let mut polys = Polys::new();
            for (x, bx) in a.blades.iter().enumerate() {
                polys
                    .entry(bx.mask)
                    .or_default()
                    .add(vec![x as u16], q(bx.sign as i64));
            }
            for (y, by) in b.blades.iter().enumerate() {
                polys
                    .entry(by.mask)
                    .or_default()
                    .add(vec![(na + y) as u16], q((sign * by.sign) as i64));
            }
            // `a − a` cancels symbolically only for the same variables; keep the union.
            let body = self.construct(out, &polys, &vars);
            let (an, bn, on) = (a.name.to_string(), b.name.to_string(), self.out_name(out));
            let _ = writeln!(
                self.code,
                "impl<T: {k}::Scalar> ::core::ops::{name}<{bn}<T>> for {an}<T> {{ type Output = {on}; #[inline] fn {method}(self, b: {bn}<T>) -> {on} {{ let a = self; {body} }} }}"
            );
        }
    }

    /// Lossless `From` between declared types whose blades nest.
    fn widening(&mut self, ai: usize, bi: usize) {
        if ai == bi {
            return;
        }
        let (a, b) = (self.ty(ai), self.ty(bi));
        if !a.masks.is_subset(&b.masks) {
            return;
        }
        let k = self.k.clone();
        let fields: String = b
            .blades
            .iter()
            .map(|fb| match a.blade(fb.mask) {
                Some(fa) => format!(
                    "{}: {}v.{}, ",
                    fb.field,
                    if fa.sign == fb.sign { "" } else { "-" },
                    fa.field
                ),
                None => format!("{}: z, ", fb.field),
            })
            .collect();
        let (an, bn) = (a.name.to_string(), b.name.to_string());
        let _ = writeln!(
            self.code,
            "impl<T: {k}::Scalar> From<{an}<T>> for {bn}<T> {{ #[inline] #[allow(unused_variables)] fn from(v: {an}<T>) -> {bn}<T> {{ let z = T::zero(); {bn} {{ {fields} }} }} }}"
        );
    }
}
