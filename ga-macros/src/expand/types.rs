//! One struct per declared type: fields, constructors, the unary operations, conversions and trait impls.

use super::*;

impl Expander<'_> {
    pub(super) fn type_block(&mut self, i: usize) {
        let k = self.k.clone();
        let t = self.ty(i);
        let name = t.name.to_string();
        let len = t.blades.len();
        let docs: String = t
            .attrs
            .iter()
            .map(|a| quote::quote!(#a).to_string() + "\n")
            .collect();
        // Memory order: the declared order, or the lanes of a `#[simd]` type.
        let fields: String = t
            .lanes
            .iter()
            .map(|&j| &t.blades[j])
            .map(|b| {
                let canon = self.m.basis.blade_name(b.mask);
                let note = if b.sign < 0 {
                    format!(" (= −{canon})")
                } else {
                    String::new()
                };
                format!(
                    "/// Coefficient of `{}`{note}.\npub {}: T,\n",
                    if b.mask == 0 { "1" } else { &b.field },
                    b.field
                )
            })
            .collect();
        let serde = if cfg!(feature = "serde") {
            format!("#[derive({k}::serde::Serialize, {k}::serde::Deserialize)] #[serde(crate = \"{k}::serde\")]")
        } else {
            String::new()
        };
        let field_list: Vec<&str> = t.blades.iter().map(|b| b.field.as_str()).collect();
        let params: String = field_list.iter().map(|f| format!("{f}: T, ")).collect();
        let blade_names: String = t
            .blades
            .iter()
            .map(|b| format!("{:?}, ", if b.mask == 0 { "1" } else { b.field.as_str() }))
            .collect();
        let zero_fields: String = field_list.iter().map(|f| format!("{f}: z, ")).collect();
        let arr_fields: String = field_list
            .iter()
            .enumerate()
            .map(|(j, f)| format!("{f}: a[{j}], "))
            .collect();
        let to_arr: String = field_list.iter().map(|f| format!("self.{f}, ")).collect();
        let to_dense: String = t
            .blades
            .iter()
            .map(|b| {
                format!(
                    "d.coeffs[{}] = {}self.{};",
                    b.mask,
                    if b.sign < 0 { "-" } else { "" },
                    b.field
                )
            })
            .collect();
        let from_dense: String = t
            .blades
            .iter()
            .map(|b| {
                format!(
                    "{}: {}d.coeffs[{}], ",
                    b.field,
                    if b.sign < 0 { "-" } else { "" },
                    b.mask
                )
            })
            .collect();
        let map_fields = |f: &dyn Fn(&crate::model::BladeModel) -> String| -> String {
            t.blades
                .iter()
                .map(|b| format!("{}: {}, ", b.field, f(b)))
                .collect()
        };
        let scale = map_fields(&|b| format!("self.{} * s", b.field));
        let neg = map_fields(&|b| format!("-self.{}", b.field));
        let unary = |op: Unary| {
            map_fields(&|b| {
                let g = blade::grade(b.mask);
                let s = match op {
                    Unary::Reverse => blade::reverse_sign(g),
                    Unary::Involute => blade::involute_sign(g),
                    _ => blade::conjugate_sign(g),
                };
                format!("{}self.{}", if s < 0 { "-" } else { "" }, b.field)
            })
        };
        let (rev, inv, conj) = (
            unary(Unary::Reverse),
            unary(Unary::Involute),
            unary(Unary::Conjugate),
        );
        let grade = map_fields(&|b| {
            format!(
                "if k == {} {{ self.{} }} else {{ z }}",
                blade::grade(b.mask),
                b.field
            )
        });
        let display: String = t
            .blades
            .iter()
            .map(|b| {
                if b.mask == 0 {
                    format!("(self.{}, None::<&str>), ", b.field)
                } else {
                    format!("(self.{}, Some({:?})), ", b.field, b.field)
                }
            })
            .collect();
        let one = if t.masks.contains(&0) {
            let fields = map_fields(&|b| if b.mask == 0 { "o".into() } else { "z".into() });
            format!(
                "/// The scalar one.\n#[inline] pub fn one() -> Self {{ let z = T::zero(); let o = T::one(); Self {{ {fields} }} }}"
            )
        } else {
            String::new()
        };
        let abs_eq: String = field_list
            .iter()
            .map(|f| format!(" && self.{f}.abs_diff_eq(&other.{f}, epsilon)"))
            .collect();
        let rel_eq: String = field_list
            .iter()
            .map(|f| format!(" && self.{f}.relative_eq(&other.{f}, epsilon, max_relative)"))
            .collect();
        let bytemuck = if cfg!(feature = "bytemuck") && t.simd {
            // Aligned to 16 bytes: padded (so not `Pod`) unless the fields fill it.
            let pod = |e: &str, per: usize| {
                if len % per == 0 {
                    format!("unsafe impl {k}::bytemuck::Pod for {name}<{e}> {{}}\n")
                } else {
                    String::new()
                }
            };
            format!(
                "unsafe impl<T: {k}::bytemuck::Zeroable> {k}::bytemuck::Zeroable for {name}<T> {{}}\n{}{}",
                pod("f32", 4),
                pod("f64", 2)
            )
        } else if cfg!(feature = "bytemuck") {
            format!(
                "unsafe impl<T: {k}::bytemuck::Zeroable> {k}::bytemuck::Zeroable for {name}<T> {{}}\nunsafe impl<T: {k}::bytemuck::Pod> {k}::bytemuck::Pod for {name}<T> {{}}"
            )
        } else {
            String::new()
        };
        // ⟨a ã⟩₀, symbolically.
        let mut norm = Polys::new();
        for (x, bx) in t.blades.iter().enumerate() {
            for (y, by) in t.blades.iter().enumerate() {
                let rs = blade::reverse_sign(blade::grade(by.mask));
                for (kk, c) in self.product(Product::Scalar, bx.mask, by.mask) {
                    norm.entry(kk).or_default().add(
                        vec![x as u16, y as u16],
                        c * q((bx.sign * by.sign * rs) as i64),
                    );
                }
            }
        }
        let vars = self.vars("self", t);
        let norm_expr = norm.get(&0).cloned().unwrap_or_default().emit(&vars);
        // The right complement's type.
        let comp_polys: Polys = t
            .blades
            .iter()
            .enumerate()
            .map(|(x, b)| {
                let (s, c) = blade::right_complement(b.mask, self.m.basis.dim());
                let mut p = Poly::default();
                p.add(vec![x as u16], q((s * b.sign) as i64));
                (c, p)
            })
            .collect();
        let comp_out = self.result_type(&comp_polys);
        let comp_name = self.out_name(comp_out);
        let comp_expr = self.construct(comp_out, &comp_polys, &vars);
        let versor_methods = if t.versor {
            let sandwich = r#"
    /// The full sandwich `a b ã` with every blade it produces (no projection): the
    /// oracle's `sandwich`. Computed densely; use `>>` for the closed form.
    #[inline]
    pub fn sandwich<B: Into<Dense<T>>>(self, b: B) -> Dense<T> { self.to_dense().sandwich(&b.into()) }"#.to_string();
            let inv = map_fields(&|b| {
                let s = blade::reverse_sign(blade::grade(b.mask));
                format!("{}self.{} * r", if s < 0 { "-" } else { "" }, b.field)
            });
            format!(
                r#"
    /// The inverse `ã / (a ã)` of a versor; `None` if `a ã` is zero.
    #[inline]
    pub fn inverse(self) -> Option<Self> {{
        let n = self.norm_squared();
        if n == T::zero() {{ return None; }}
        let r = T::one() / n;
        Some(Self {{ {inv} }})
    }}{sandwich}"#
            )
        } else {
            String::new()
        };
        let exp_log = self.exp_log(i);
        let tie_docs = self.tie_docs(i);
        let consts = |ty: &str, zero: &str, one: &str| -> String {
            let zeros = map_fields(&|_| zero.to_string());
            let ones = map_fields(&|b| if b.mask == 0 { one.into() } else { zero.into() });
            let one_const = if t.masks.contains(&0) {
                format!("/// The scalar one.\npub const ONE: Self = Self {{ {ones} }};")
            } else {
                String::new()
            };
            format!(
                "impl {name}<{ty}> {{\n/// Zero (every coefficient `0`).\npub const ZERO: Self = Self {{ {zeros} }};\n{one_const}\n}}"
            )
        };
        let consts = consts("f64", "0.0f64", "1.0f64") + &consts("f32", "0.0f32", "1.0f32");
        let (repr, simd_docs) = if t.simd {
            let order: Vec<&str> = t
                .lanes
                .iter()
                .map(|&j| {
                    let b = &t.blades[j];
                    if b.mask == 0 {
                        "1"
                    } else {
                        b.field.as_str()
                    }
                })
                .collect();
            (
                "#[repr(C, align(16))]",
                format!(
                    "///\n/// `#[simd]`: stored in SIMD lanes, groups of four in the order `{}` (the fields, `new` and `to_array` keep the declared order); its geometric products with `#[simd]` types and its `>>` on them are lane-wise for `f32` and `f64`.\n",
                    order.join(", ")
                ),
            )
        } else {
            ("#[repr(C)]", String::new())
        };
        let _ = write!(
            self.code,
            r#"
{docs}{tie_docs}{simd_docs}#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
{repr}
{serde}
pub struct {name}<T = f64> {{
{fields}}}

impl<T: {k}::Scalar> {name}<T> {{
    /// The blades stored, as declared (`"1"` is the scalar).
    pub const BLADES: [&'static str; {len}] = [{blade_names}];
    /// A value from its coefficients, in declared order.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub const fn new({params}) -> Self {{ Self {{ {field_list} }} }}
    /// Zero.
    #[inline]
    pub fn zero() -> Self {{ let z = T::zero(); Self {{ {zero_fields} }} }}
    {one}
    /// A value from its coefficients, in declared order.
    #[inline]
    pub const fn from_array(a: [T; {len}]) -> Self {{ Self {{ {arr_fields} }} }}
    /// The coefficients, in declared order.
    #[inline]
    pub const fn to_array(self) -> [T; {len}] {{ [{to_arr}] }}
    /// The dense multivector with the same value.
    #[inline]
    pub fn to_dense(self) -> Dense<T> {{ let mut d = Dense::<T>::zero(); {to_dense} d }}
    /// The projection of a dense multivector onto this type's blades (other blades are dropped).
    #[inline]
    pub fn from_dense(d: Dense<T>) -> Self {{ Self {{ {from_dense} }} }}
    /// Multiplication by a scalar.
    #[inline]
    pub fn scale(self, s: T) -> Self {{ Self {{ {scale} }} }}
    /// The reverse `ã`.
    #[inline]
    pub fn reverse(self) -> Self {{ Self {{ {rev} }} }}
    /// The grade involution.
    #[inline]
    pub fn involute(self) -> Self {{ Self {{ {inv} }} }}
    /// The Clifford conjugate.
    #[inline]
    pub fn conjugate(self) -> Self {{ Self {{ {conj} }} }}
    /// The grade-`k` part.
    #[inline]
    pub fn grade(self, k: u32) -> Self {{ let z = T::zero(); Self {{ {grade} }} }}
    /// `⟨a ã⟩₀`, the squared norm (negative or zero for some blades of indefinite metrics).
    #[inline]
    pub fn norm_squared(self) -> T {{ {norm_expr} }}
    /// The right complement `J(a)` (operator `!`).
    #[inline]
    pub fn right_complement(self) -> {comp_name} {{ {comp_expr} }}
}}

impl<T: {k}::Scalar + {k}::num_traits::Float> {name}<T> {{
    /// `√|⟨a ã⟩₀|`.
    #[inline]
    pub fn norm(self) -> T {{ self.norm_squared().abs().sqrt() }}
    /// `a / √|⟨a ã⟩₀|`; `None` when the norm is zero or not finite.
    #[inline]
    pub fn normalized(self) -> Option<Self> {{
        let n = self.norm();
        if n == T::zero() || !n.is_finite() {{ None }} else {{ Some(self.scale(T::one() / n)) }}
    }}
    {versor_methods}
    {exp_log}
}}

impl<T: {k}::Scalar> ::core::ops::Not for {name}<T> {{
    type Output = {comp_name};
    #[inline]
    fn not(self) -> {comp_name} {{ self.right_complement() }}
}}
impl<T: {k}::Scalar> ::core::ops::Neg for {name}<T> {{
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {{ Self {{ {neg} }} }}
}}
impl<T: {k}::Scalar> From<{name}<T>> for Dense<T> {{
    #[inline]
    fn from(v: {name}<T>) -> Dense<T> {{ v.to_dense() }}
}}
{consts}
impl ::core::ops::Mul<{name}<f64>> for f64 {{ type Output = {name}<f64>; #[inline] fn mul(self, v: {name}<f64>) -> {name}<f64> {{ v.scale(self) }} }}
impl ::core::ops::Mul<{name}<f32>> for f32 {{ type Output = {name}<f32>; #[inline] fn mul(self, v: {name}<f32>) -> {name}<f32> {{ v.scale(self) }} }}
impl ::core::ops::Mul<f64> for {name}<f64> {{ type Output = Self; #[inline] fn mul(self, s: f64) -> Self {{ self.scale(s) }} }}
impl ::core::ops::Mul<f32> for {name}<f32> {{ type Output = Self; #[inline] fn mul(self, s: f32) -> Self {{ self.scale(s) }} }}
impl ::core::ops::Div<f64> for {name}<f64> {{ type Output = Self; #[inline] fn div(self, s: f64) -> Self {{ self.scale(1.0 / s) }} }}
impl ::core::ops::Div<f32> for {name}<f32> {{ type Output = Self; #[inline] fn div(self, s: f32) -> Self {{ self.scale(1.0 / s) }} }}
impl<T: {k}::Scalar + ::core::fmt::Display + PartialOrd> ::core::fmt::Display for {name}<T> {{
    fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {{
        {k}::dense::write_terms(f, [{display}].into_iter())
    }}
}}
impl<T: {k}::Scalar + {k}::approx::AbsDiffEq<Epsilon = T>> {k}::approx::AbsDiffEq for {name}<T> {{
    type Epsilon = T;
    fn default_epsilon() -> T {{ T::default_epsilon() }}
    fn abs_diff_eq(&self, other: &Self, epsilon: T) -> bool {{ true{abs_eq} }}
}}
impl<T: {k}::Scalar + {k}::approx::RelativeEq<Epsilon = T>> {k}::approx::RelativeEq for {name}<T> {{
    fn default_max_relative() -> T {{ T::default_max_relative() }}
    fn relative_eq(&self, other: &Self, epsilon: T, max_relative: T) -> bool {{ true{rel_eq} }}
}}
{bytemuck}
"#,
            field_list = field_list.join(", "),
        );
    }

    /// Doc lines for a type with exactly the blades of another declared type: which
    /// of them products return (the first declared).
    fn tie_docs(&self, i: usize) -> String {
        let t = self.ty(i);
        let same: Vec<usize> = (0..self.m.types.len())
            .filter(|&j| self.ty(j).masks == t.masks)
            .collect();
        if same.len() < 2 {
            return String::new();
        }
        let first = &self.ty(same[0]).name;
        let others: Vec<String> = same
            .iter()
            .filter(|&&j| j != i)
            .map(|&j| format!("`{}`", self.ty(j).name))
            .collect();
        let others = others.join(", ");
        let rule = "(a result's type is the smallest declared type holding its blades, ties to the first declared)";
        if same[0] == i {
            format!(
                "///\n/// Has exactly the blades of {others}, declared later: a product or sum whose result fits both (and no smaller type) is typed `{first}` {rule}; convert with `From`.\n"
            )
        } else {
            format!(
                "///\n/// Has exactly the blades of `{first}`, declared first: a product or sum whose result fits both (and no smaller type) is typed `{first}`, not `{}` {rule}; convert with `{}::from`.\n",
                t.name, t.name
            )
        }
    }
}
