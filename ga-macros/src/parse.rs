//! Parsing the `algebra!` input into a syntax tree, keeping spans for errors.

use proc_macro2::Span;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{
    braced, bracketed, parenthesized, Attribute, Expr, Ident, LitInt, Path, Token, Visibility,
};

/// The whole input: `#[attrs] vis mod name { items }`.
pub struct Input {
    pub attrs: Vec<Attribute>,
    pub vis: Visibility,
    pub name: Ident,
    pub items: Vec<Item>,
    pub brace_span: Span,
}

/// One `key = value;` or `types { … }` item.
pub enum Item {
    /// `basis = (p, q, r);` or `basis = [name = square | name = combination | name, …];`
    Basis(Ident, BasisSpec),
    /// `orthonormal = [e1 = 1, …];` the basis the combinations are written over.
    Orthonormal(Ident, Vec<VectorDecl>),
    /// `products = [geometric, outer, …];`
    Products(Ident, Vec<Ident>),
    /// `crate = path;` the façade's path in generated code (default `::ga`).
    Crate(Path),
    /// `types { … }`
    Types(Ident, Vec<TypeDecl>),
}

pub enum BasisSpec {
    Signature(Span, [LitInt; 3]),
    Vectors(Span, Vec<VectorDecl>),
}

/// `name`, or `name = expression` (a square for an orthonormal basis, a combination
/// for a basis change).
pub struct VectorDecl {
    pub name: Ident,
    pub value: Option<Expr>,
}

/// `#[attrs] Name = [blade, …];`
pub struct TypeDecl {
    pub attrs: Vec<Attribute>,
    pub name: Ident,
    pub blades: Vec<BladeDecl>,
    pub bracket_span: Span,
}

/// A blade as written: `1` for the scalar or an identifier like `e12` / `e1ei`.
pub enum BladeDecl {
    Scalar(LitInt),
    Named(Ident),
}

impl BladeDecl {
    pub fn span(&self) -> Span {
        match self {
            BladeDecl::Scalar(l) => l.span(),
            BladeDecl::Named(i) => i.span(),
        }
    }
}

impl Parse for Input {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = input.call(Attribute::parse_outer)?;
        let vis: Visibility = input.parse()?;
        input.parse::<Token![mod]>()?;
        let name: Ident = input.parse()?;
        let content;
        let brace = braced!(content in input);
        let mut items = Vec::new();
        while !content.is_empty() {
            items.push(content.parse()?);
        }
        if !input.is_empty() {
            return Err(input.error("unexpected tokens after the algebra's module"));
        }
        Ok(Input {
            attrs,
            vis,
            name,
            items,
            brace_span: brace.span.join(),
        })
    }
}

impl Parse for Item {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        if input.peek(Token![crate]) {
            input.parse::<Token![crate]>()?;
            input.parse::<Token![=]>()?;
            let path: Path = input.parse()?;
            input.parse::<Token![;]>()?;
            return Ok(Item::Crate(path));
        }
        let key: Ident = input.parse()?;
        match key.to_string().as_str() {
            "types" => {
                let content;
                braced!(content in input);
                let mut types = Vec::new();
                while !content.is_empty() {
                    types.push(content.parse()?);
                }
                Ok(Item::Types(key, types))
            }
            "basis" => {
                input.parse::<Token![=]>()?;
                let spec = if input.peek(syn::token::Paren) {
                    let content;
                    let paren = parenthesized!(content in input);
                    let nums = Punctuated::<LitInt, Token![,]>::parse_terminated(&content)?;
                    let nums: Vec<LitInt> = nums.into_iter().collect();
                    let [p, q, r]: [LitInt; 3] = nums.try_into().map_err(|_| {
                        syn::Error::new(
                            paren.span.join(),
                            "a signature is written `(p, q, r)`: three non-negative integers",
                        )
                    })?;
                    BasisSpec::Signature(paren.span.join(), [p, q, r])
                } else {
                    let content;
                    let bracket = bracketed!(content in input);
                    let vectors = parse_vectors(&content)?;
                    BasisSpec::Vectors(bracket.span.join(), vectors)
                };
                input.parse::<Token![;]>()?;
                Ok(Item::Basis(key, spec))
            }
            "orthonormal" => {
                input.parse::<Token![=]>()?;
                let content;
                bracketed!(content in input);
                let vectors = parse_vectors(&content)?;
                input.parse::<Token![;]>()?;
                Ok(Item::Orthonormal(key, vectors))
            }
            "products" => {
                input.parse::<Token![=]>()?;
                let content;
                bracketed!(content in input);
                let names = Punctuated::<Ident, Token![,]>::parse_terminated(&content)?;
                input.parse::<Token![;]>()?;
                Ok(Item::Products(key, names.into_iter().collect()))
            }
            _ => Err(syn::Error::new(
                key.span(),
                "expected `basis`, `orthonormal`, `products`, `crate` or `types`",
            )),
        }
    }
}

fn parse_vectors(content: ParseStream) -> syn::Result<Vec<VectorDecl>> {
    let mut out = Vec::new();
    while !content.is_empty() {
        let name: Ident = content.parse()?;
        let value = if content.peek(Token![=]) {
            content.parse::<Token![=]>()?;
            Some(content.parse::<Expr>()?)
        } else {
            None
        };
        out.push(VectorDecl { name, value });
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    Ok(out)
}

impl Parse for TypeDecl {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = input.call(Attribute::parse_outer)?;
        let name: Ident = input.parse()?;
        input.parse::<Token![=]>()?;
        let content;
        let bracket = bracketed!(content in input);
        let mut blades = Vec::new();
        while !content.is_empty() {
            if content.peek(LitInt) {
                blades.push(BladeDecl::Scalar(content.parse()?));
            } else {
                blades.push(BladeDecl::Named(content.parse()?));
            }
            if content.is_empty() {
                break;
            }
            content.parse::<Token![,]>()?;
        }
        input.parse::<Token![;]>()?;
        Ok(TypeDecl {
            attrs,
            name,
            blades,
            bracket_span: bracket.span.join(),
        })
    }
}
