//! Checking the parsed input and building the algebra's model: the basis (through
//! `ga-core`'s exact engine) and the declared types as blade masks with signs.

use crate::names;
use crate::parse::{BasisSpec, BladeDecl, Input, Item, TypeDecl, VectorDecl};
use ga_core::basis::{Basis, BasisError, Rational, MAX_DIM};
use ga_core::Product;
use num_traits::{One, Zero};
use proc_macro2::{Span, TokenStream};
use quote::{quote, ToTokens};
use std::collections::BTreeSet;
use syn::{Attribute, Expr, Ident, Lit, Visibility};

/// The checked algebra.
pub struct Model {
    pub attrs: Vec<Attribute>,
    pub vis: Visibility,
    pub module: Ident,
    /// The marker type implementing `ga::Algebra` (the module name in UpperCamelCase).
    pub marker: String,
    pub basis: Basis,
    pub types: Vec<TypeModel>,
    pub products: Vec<Product>,
    /// Whether addition and subtraction between types are generated.
    pub sums: bool,
    /// The façade crate's path in generated code.
    pub krate: TokenStream,
    /// Old spellings used in the input (each gets a deprecation warning).
    pub deprecated: Vec<Deprecated>,
}

/// A declared type.
pub struct TypeModel {
    pub attrs: Vec<Attribute>,
    pub name: Ident,
    pub versor: bool,
    /// `#[versor(closed_form = [...])]`: the types whose `>>` is emitted in closed form
    /// (all others as two products); `None` lets the macro choose.
    pub closed_form: Option<Vec<Ident>>,
    /// `#[versor(apply = [...])]`: the only types `>>` is generated for.
    pub apply_to: Option<Vec<Ident>>,
    pub blades: Vec<BladeModel>,
    pub masks: BTreeSet<usize>,
    /// `#[simd]`: the fields stored in lanes, in the order `lanes` (indices into
    /// `blades`, memory order); the declared order otherwise.
    pub simd: bool,
    pub lanes: Vec<usize>,
}

/// A stored blade: the canonical blade `mask` times `sign` is the blade as declared.
pub struct BladeModel {
    pub mask: usize,
    pub sign: i32,
    pub field: String,
}

impl TypeModel {
    /// The blade stored for the canonical `mask`, if any.
    pub fn blade(&self, mask: usize) -> Option<&BladeModel> {
        self.blades.iter().find(|b| b.mask == mask)
    }
}

/// The errors of one invocation, gathered so that all of them are reported at once.
#[derive(Default)]
pub struct Errors(Option<syn::Error>);

impl Errors {
    pub fn push(&mut self, e: syn::Error) {
        match &mut self.0 {
            Some(all) => all.combine(e),
            None => self.0 = Some(e),
        }
    }

    /// The value of `r`, or `None` with its error kept.
    pub fn ok<T>(&mut self, r: syn::Result<T>) -> Option<T> {
        match r {
            Ok(v) => Some(v),
            Err(e) => {
                self.push(e);
                None
            }
        }
    }

    pub fn finish(self) -> syn::Result<()> {
        self.0.map_or(Ok(()), Err)
    }
}

/// A products-list name that still works but is spelled the old way: the token and
/// the note of the deprecation warning emitted for it.
pub struct Deprecated {
    pub token: Ident,
    pub note: String,
}

impl Model {
    /// Checks the input and builds the model, reporting every error found (not only
    /// the first): each is at its own token.
    pub fn new(input: Input) -> syn::Result<Model> {
        let mut errors = Errors::default();
        let mut basis_item = None;
        let mut ortho_item = None;
        let mut products_item = None;
        let mut krate = None;
        let mut types_item = None;
        for item in input.items {
            let r = match item {
                Item::Basis(key, spec) => set_once(&mut basis_item, key.span(), spec, "basis"),
                Item::Orthonormal(key, v) => {
                    set_once(&mut ortho_item, key.span(), (key, v), "orthonormal")
                }
                Item::Products(key, p) => set_once(&mut products_item, key.span(), p, "products"),
                Item::Crate(path) => {
                    let span = path
                        .segments
                        .first()
                        .map(|s| s.ident.span())
                        .unwrap_or_else(Span::call_site);
                    set_once(&mut krate, span, path.into_token_stream(), "crate")
                }
                Item::Types(key, t) => set_once(&mut types_item, key.span(), (key, t), "types"),
            };
            errors.ok(r);
        }
        let marker = errors.ok(names::marker(&input.name));
        let basis = match basis_item {
            Some(spec) => errors.ok(build_basis(spec, ortho_item)),
            None => {
                errors.push(syn::Error::new(
                    input.brace_span,
                    "missing `basis = (p, q, r);` or `basis = [e1 = 1, …];`",
                ));
                None
            }
        };
        let (products, sums, deprecated) = match products_item {
            None => (Product::ALL.to_vec(), true, Vec::new()),
            Some(names) => products_list(names, &mut errors),
        };
        let mut types: Vec<TypeModel> = Vec::new();
        match types_item {
            None => errors.push(syn::Error::new(
                input.brace_span,
                "missing `types { Name = [blades…]; … }`",
            )),
            Some((key, decls)) if decls.is_empty() => {
                errors.push(syn::Error::new(key.span(), "declare at least one type"))
            }
            Some((_, decls)) => {
                let mut seen: Vec<String> = Vec::new();
                for decl in decls {
                    let name = decl.name.to_string();
                    if seen.contains(&name) {
                        errors.push(syn::Error::new(
                            decl.name.span(),
                            format!("type `{name}` is declared twice"),
                        ));
                    } else {
                        errors.ok(names::check_type_name(
                            &decl.name,
                            marker.as_deref().unwrap_or(""),
                        ));
                        seen.push(name);
                    }
                    if let Some(ty) = build_type(basis.as_ref(), decl, &mut errors) {
                        types.push(ty);
                    }
                }
            }
        }
        errors.finish()?;
        let (Some(basis), Some(marker)) = (basis, marker) else {
            // Both are `None` only after an error, which `finish` returned.
            return Err(syn::Error::new(input.brace_span, "invalid algebra"));
        };
        crate::expand::versor::check_overrides(&basis, &types)?;
        Ok(Model {
            attrs: input.attrs,
            vis: input.vis,
            module: input.name,
            marker,
            basis,
            types,
            products,
            sums,
            krate: krate.unwrap_or_else(|| quote!(::ga)),
            deprecated,
        })
    }

    /// The smallest declared type holding every blade of `masks`, ties to the first
    /// declared.
    pub fn smallest_type(&self, masks: &BTreeSet<usize>) -> Option<usize> {
        self.smallest_type_where(masks, |_| true)
    }

    /// [`smallest_type`](Self::smallest_type) among the types accepted by `accept`.
    pub fn smallest_type_where(
        &self,
        masks: &BTreeSet<usize>,
        accept: impl Fn(&TypeModel) -> bool,
    ) -> Option<usize> {
        let mut best: Option<usize> = None;
        for (i, t) in self.types.iter().enumerate() {
            if masks.is_subset(&t.masks)
                && accept(t)
                && best.map_or(true, |b| t.masks.len() < self.types[b].masks.len())
            {
                best = Some(i);
            }
        }
        best
    }
}

fn set_once<T>(slot: &mut Option<T>, span: Span, value: T, what: &str) -> syn::Result<()> {
    if slot.is_some() {
        return Err(syn::Error::new(span, format!("`{what}` is given twice")));
    }
    *slot = Some(value);
    Ok(())
}

fn basis_error(span: Span, e: BasisError) -> syn::Error {
    syn::Error::new(span, e.to_string())
}

fn build_basis(spec: BasisSpec, ortho: Option<(Ident, Vec<VectorDecl>)>) -> syn::Result<Basis> {
    match (spec, ortho) {
        (BasisSpec::Signature(span, nums), None) => {
            let mut v = [0usize; 3];
            for (slot, lit) in v.iter_mut().zip(&nums) {
                *slot = lit.base10_parse::<usize>().map_err(|_| {
                    syn::Error::new(lit.span(), "a signature count is a non-negative integer")
                })?;
            }
            let n = v[0] + v[1] + v[2];
            if n == 0 || n > MAX_DIM {
                return Err(syn::Error::new(
                    span,
                    format!("an algebra needs 1 to {MAX_DIM} basis vectors; (p, q, r) gives {n}"),
                ));
            }
            Basis::signature(v[0], v[1], v[2]).map_err(|e| basis_error(span, e))
        }
        (BasisSpec::Signature(span, _), Some((key, _))) => Err(syn::Error::new(
            key.span().join(span).unwrap_or(span),
            "`orthonormal` goes with a basis of combinations `basis = [name = …, …]`, not a signature",
        )),
        (BasisSpec::Vectors(span, vectors), None) => {
            let (names, squares) = read_squares(&vectors, true)?;
            if names.is_empty() || names.len() > MAX_DIM {
                return Err(syn::Error::new(span, format!("an algebra needs 1 to {MAX_DIM} basis vectors")));
            }
            let refs: Vec<&str> = names.iter().map(String::as_str).collect();
            Basis::orthogonal(&refs, &squares).map_err(|e| basis_error(span, e))
        }
        (BasisSpec::Vectors(span, vectors), Some((key, ortho))) => {
            let (onames, osquares) = read_squares(&ortho, false)?;
            if onames.is_empty() || onames.len() > MAX_DIM {
                return Err(syn::Error::new(key.span(), format!("an algebra needs 1 to {MAX_DIM} basis vectors")));
            }
            if vectors.len() != onames.len() {
                return Err(syn::Error::new(
                    span,
                    format!(
                        "the basis needs {} vectors, one per orthonormal vector; found {}",
                        onames.len(),
                        vectors.len()
                    ),
                ));
            }
            let mut names: Vec<String> = Vec::new();
            let mut combos = Vec::new();
            for v in &vectors {
                check_vector_name(&v.name, &names)?;
                let coeffs = match &v.value {
                    None => {
                        let idx = onames.iter().position(|n| v.name == n).ok_or_else(|| {
                            syn::Error::new(
                                v.name.span(),
                                format!("`{}` is not an orthonormal vector; write it as a combination, `{} = …`", v.name, v.name),
                            )
                        })?;
                        let mut c = vec![Rational::zero(); onames.len()];
                        c[idx] = Rational::one();
                        c
                    }
                    Some(expr) => match eval_linear(expr, &onames)? {
                        Linear::Vector(c) => c,
                        Linear::Scalar(_) => {
                            return Err(syn::Error::new_spanned(expr, "a basis vector must be a combination of orthonormal vectors, not a number"))
                        }
                    },
                };
                names.push(v.name.to_string());
                combos.push(coeffs);
            }
            let orefs: Vec<&str> = onames.iter().map(String::as_str).collect();
            let pairs: Vec<(&str, Vec<Rational>)> =
                names.iter().map(String::as_str).zip(combos).collect();
            Basis::with_change(&orefs, &osquares, &pairs).map_err(|e| basis_error(span, e))
        }
    }
}

/// The names and squares of an orthonormal basis `[e1 = 1, …]`, every mistake
/// reported. `basis` is whether it is the `basis` item (whose messages point to
/// `orthonormal` for other metrics) rather than the `orthonormal` one.
fn read_squares(vectors: &[VectorDecl], basis: bool) -> syn::Result<(Vec<String>, Vec<i64>)> {
    let mut errors = Errors::default();
    let mut names = Vec::new();
    let mut squares = Vec::new();
    for v in vectors {
        let name_ok = errors.ok(check_vector_name(&v.name, &names)).is_some();
        let Some(value) = v.value.as_ref() else {
            errors.push(syn::Error::new(
                v.name.span(),
                if basis {
                    format!(
                        "give the square of `{}`: `{} = 1`, `-1` or `0`",
                        v.name, v.name
                    )
                } else {
                    format!("give the square of `{}`", v.name)
                },
            ));
            continue;
        };
        let Some(sq) = errors.ok(eval_integer(value)) else {
            continue;
        };
        if !(-1..=1).contains(&sq) {
            errors.push(syn::Error::new_spanned(
                value,
                if basis {
                    "an orthonormal basis vector squares to 1, -1 or 0 (for other metrics declare `orthonormal = [...]` and combinations)"
                } else {
                    "an orthonormal basis vector squares to 1, -1 or 0"
                },
            ));
            continue;
        }
        if name_ok {
            names.push(v.name.to_string());
            squares.push(sq);
        }
    }
    errors.finish()?;
    Ok((names, squares))
}

fn check_vector_name(name: &Ident, previous: &[String]) -> syn::Result<()> {
    let s = name.to_string();
    if previous.contains(&s) {
        return Err(syn::Error::new(
            name.span(),
            format!("basis vector `{s}` is declared twice"),
        ));
    }
    if s == "scalar" {
        return Err(syn::Error::new(
            name.span(),
            "`scalar` is reserved for the scalar blade's field",
        ));
    }
    Ok(())
}

enum Linear {
    Scalar(Rational),
    Vector(Vec<Rational>),
}

fn eval_integer(expr: &Expr) -> syn::Result<i64> {
    match eval_linear(expr, &[])? {
        Linear::Scalar(q) if q.is_integer() => Ok(*q.numer()),
        _ => Err(syn::Error::new_spanned(expr, "expected an integer")),
    }
}

fn parse_decimal(text: &str) -> Option<Rational> {
    let text = text
        .trim_end_matches("f64")
        .trim_end_matches("f32")
        .replace('_', "");
    if text.contains(['e', 'E']) {
        return None;
    }
    let (int, frac) = text.split_once('.').unwrap_or((&text, ""));
    let digits = format!("{int}{frac}");
    let num: i64 = digits.parse().ok()?;
    let den = 10i64.checked_pow(frac.len() as u32)?;
    Some(Rational::new(num, den))
}

fn eval_linear(expr: &Expr, names: &[String]) -> syn::Result<Linear> {
    use syn::{BinOp, UnOp};
    let n = names.len();
    match expr {
        Expr::Paren(p) => eval_linear(&p.expr, names),
        Expr::Group(g) => eval_linear(&g.expr, names),
        Expr::Lit(l) => match &l.lit {
            Lit::Int(i) => Ok(Linear::Scalar(Rational::from_integer(
                i.base10_parse::<i64>()
                    .map_err(|e| syn::Error::new(i.span(), e))?,
            ))),
            Lit::Float(f) => parse_decimal(&f.to_string())
                .map(Linear::Scalar)
                .ok_or_else(|| {
                    syn::Error::new(
                        f.span(),
                        "write the coefficient as a decimal or a fraction like `1 / 2`",
                    )
                }),
            _ => Err(syn::Error::new_spanned(l, "expected a number")),
        },
        Expr::Path(p) => {
            let id = p
                .path
                .get_ident()
                .ok_or_else(|| syn::Error::new_spanned(p, "expected a basis vector name"))?;
            let idx = names.iter().position(|x| id == x).ok_or_else(|| {
                syn::Error::new(
                    id.span(),
                    if names.is_empty() {
                        "expected a number".to_string()
                    } else {
                        format!(
                            "`{id}` is not a vector of the orthonormal basis ({})",
                            names.join(", ")
                        )
                    },
                )
            })?;
            let mut v = vec![Rational::zero(); n];
            v[idx] = Rational::one();
            Ok(Linear::Vector(v))
        }
        Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => Ok(match eval_linear(&u.expr, names)? {
            Linear::Scalar(s) => Linear::Scalar(-s),
            Linear::Vector(v) => Linear::Vector(v.into_iter().map(|c| -c).collect()),
        }),
        Expr::Binary(b) => {
            let l = eval_linear(&b.left, names)?;
            let r = eval_linear(&b.right, names)?;
            match (&b.op, l, r) {
                (BinOp::Add(_), Linear::Scalar(x), Linear::Scalar(y)) => Ok(Linear::Scalar(x + y)),
                (BinOp::Sub(_), Linear::Scalar(x), Linear::Scalar(y)) => Ok(Linear::Scalar(x - y)),
                (BinOp::Add(_), Linear::Vector(x), Linear::Vector(y)) => Ok(Linear::Vector(
                    x.iter().zip(&y).map(|(a, b)| a + b).collect(),
                )),
                (BinOp::Sub(_), Linear::Vector(x), Linear::Vector(y)) => Ok(Linear::Vector(
                    x.iter().zip(&y).map(|(a, b)| a - b).collect(),
                )),
                (BinOp::Mul(_), Linear::Scalar(x), Linear::Scalar(y)) => Ok(Linear::Scalar(x * y)),
                (BinOp::Mul(_), Linear::Scalar(s), Linear::Vector(v))
                | (BinOp::Mul(_), Linear::Vector(v), Linear::Scalar(s)) => {
                    Ok(Linear::Vector(v.into_iter().map(|c| c * s).collect()))
                }
                (BinOp::Div(_), l, Linear::Scalar(s)) => {
                    if s.is_zero() {
                        return Err(syn::Error::new_spanned(&b.right, "division by zero"));
                    }
                    Ok(match l {
                        Linear::Scalar(x) => Linear::Scalar(x / s),
                        Linear::Vector(v) => Linear::Vector(v.into_iter().map(|c| c / s).collect()),
                    })
                }
                _ => Err(syn::Error::new_spanned(
                    expr,
                    "a combination is linear: vectors added, subtracted, and scaled by numbers",
                )),
            }
        }
        _ => Err(syn::Error::new_spanned(
            expr,
            "expected a number or a linear combination of basis vectors",
        )),
    }
}

/// Every way of reading `text` as a sequence of the named vectors.
fn tokenizations(text: &str, names: &[&str]) -> Vec<Vec<usize>> {
    if text.is_empty() {
        return vec![Vec::new()];
    }
    let mut out = Vec::new();
    for (i, n) in names.iter().enumerate() {
        if !n.is_empty() && text.starts_with(n) {
            for mut rest in tokenizations(&text[n.len()..], names) {
                rest.insert(0, i);
                out.push(rest);
            }
        }
    }
    out
}

/// Reads a blade name (`e12`, `e1e2`, `e1ei`, `e1i` …) as vector indices.
pub fn parse_blade(ident: &Ident, basis: &Basis) -> syn::Result<(usize, i32)> {
    let text = ident.to_string();
    let names: Vec<&str> = basis.names().iter().map(String::as_str).collect();
    let mut readings = tokenizations(&text, &names);
    if let Some(rest) = text.strip_prefix('e') {
        if names.iter().all(|n| n.starts_with('e') && n.len() > 1) {
            let suffixes: Vec<&str> = names.iter().map(|n| &n[1..]).collect();
            readings.extend(tokenizations(rest, &suffixes));
        }
    }
    readings.sort();
    readings.dedup();
    let reading = match readings.len() {
        0 => {
            return Err(syn::Error::new(
                ident.span(),
                format!(
                    "`{text}` is not a blade of this algebra: write the basis vectors' names one after another (vectors: {}), or `1` for the scalar",
                    names.join(", ")
                ),
            ))
        }
        1 => readings.pop().unwrap_or_default(),
        _ => {
            let shown: Vec<String> = readings
                .iter()
                .map(|r| r.iter().map(|&i| names[i]).collect::<Vec<_>>().join("∧"))
                .collect();
            return Err(syn::Error::new(
                ident.span(),
                format!("`{text}` is ambiguous: it reads as {}", shown.join(" or ")),
            ));
        }
    };
    let mut mask = 0usize;
    for &i in &reading {
        if mask & (1 << i) != 0 {
            return Err(syn::Error::new(
                ident.span(),
                format!(
                    "`{text}` repeats the vector `{}`: a blade has distinct factors",
                    names[i]
                ),
            ));
        }
        mask |= 1 << i;
    }
    // Sign of the permutation sorting the factors.
    let mut sign = 1;
    for a in 0..reading.len() {
        for b in a + 1..reading.len() {
            if reading[a] > reading[b] {
                sign = -sign;
            }
        }
    }
    Ok((mask, sign))
}

/// The products list: the products, whether sums are generated, and the old
/// spellings used. `scalar_product` is the product's name (the method's); `scalar`
/// is its old spelling, still accepted with a deprecation warning.
fn products_list(names: Vec<Ident>, errors: &mut Errors) -> (Vec<Product>, bool, Vec<Deprecated>) {
    let mut products = Vec::new();
    let mut sums = false;
    let mut deprecated = Vec::new();
    for name in names {
        let s = name.to_string();
        let product = match s.as_str() {
            "sum" => {
                sums = true;
                continue;
            }
            "scalar_product" => Some(Product::Scalar),
            "scalar" => {
                deprecated.push(Deprecated {
                    note: "`scalar` in `products = [...]` is spelled `scalar_product`, like the method".into(),
                    token: name.clone(),
                });
                Some(Product::Scalar)
            }
            _ => Product::ALL
                .into_iter()
                .find(|p| p.name() == s && *p != Product::Scalar),
        };
        match product {
            Some(p) if !products.contains(&p) => products.push(p),
            Some(_) => {}
            None => errors.push(syn::Error::new(
                name.span(),
                format!("unknown product; expected one of {PRODUCT_NAMES}"),
            )),
        }
    }
    (products, sums, deprecated)
}

/// The names accepted in `products = [...]`.
pub const PRODUCT_NAMES: &str = "geometric, outer, left_contraction, right_contraction, scalar_product, fat_dot, commutator, regressive, sum";

/// The declared type, or `None` after recording its errors (every blade is checked).
/// Without a basis only the attributes and the blade list's shape can be checked.
fn build_type(basis: Option<&Basis>, decl: TypeDecl, errors: &mut Errors) -> Option<TypeModel> {
    let mut ok = true;
    let mut versor = false;
    let mut simd = false;
    let mut closed_form = None;
    let mut apply_to = None;
    let mut attrs = Vec::new();
    for attr in decl.attrs {
        if attr.path().is_ident("versor") {
            match crate::expand::versor::parse_versor_attr(&attr) {
                Ok(options) => {
                    closed_form = options.closed_form;
                    apply_to = options.apply;
                    versor = true;
                }
                Err(e) => {
                    errors.push(e);
                    ok = false;
                }
            }
        } else if attr.path().is_ident("simd") {
            match attr.meta.require_path_only() {
                Ok(_) => simd = true,
                Err(_) => {
                    errors.push(syn::Error::new_spanned(attr, "`#[simd]` takes no options"));
                    ok = false;
                }
            }
        } else if attr.path().is_ident("doc") {
            attrs.push(attr);
        } else {
            errors.push(syn::Error::new_spanned(
                attr,
                "a type takes doc comments, `#[versor]` and `#[simd]` only",
            ));
            ok = false;
        }
    }
    if decl.blades.is_empty() {
        errors.push(syn::Error::new(
            decl.bracket_span,
            format!("type `{}` has no blades", decl.name),
        ));
        return None;
    }
    let mut blades: Vec<BladeModel> = Vec::new();
    for b in &decl.blades {
        let parsed = match b {
            BladeDecl::Scalar(lit) => {
                if lit.base10_digits() == "1" {
                    Some((0, 1, "scalar".to_string()))
                } else {
                    errors.push(syn::Error::new(
                        lit.span(),
                        "the scalar blade is written `1`",
                    ));
                    None
                }
            }
            BladeDecl::Named(id) => match basis {
                Some(basis) => errors
                    .ok(parse_blade(id, basis))
                    .map(|(m, s)| (m, s, id.to_string())),
                None => None,
            },
        };
        let Some((mask, sign, field)) = parsed else {
            ok = false;
            continue;
        };
        if let Some(prev) = blades.iter().find(|x| x.mask == mask) {
            errors.push(syn::Error::new(
                b.span(),
                format!(
                    "this blade is already in `{}` as `{}`",
                    decl.name, prev.field
                ),
            ));
            ok = false;
            continue;
        }
        blades.push(BladeModel { mask, sign, field });
    }
    if !ok || basis.is_none() {
        return None;
    }
    let masks = blades.iter().map(|b| b.mask).collect();
    let declared: Vec<usize> = blades.iter().map(|b| b.mask).collect();
    let lanes = match basis {
        Some(basis) if simd => crate::expand::simd::lane_order(&declared, &|x, y| {
            basis.geometric(x, y).into_iter().map(|(k, _)| k).collect()
        }),
        _ => (0..declared.len()).collect(),
    };
    Some(TypeModel {
        attrs,
        name: decl.name,
        versor,
        closed_form,
        apply_to,
        blades,
        masks,
        simd,
        lanes,
    })
}
