//! The `algebra!` macro: typed sparse geometric algebra generated at compile time.
//!
//! Use it through the `ga` crate, which re-exports it with the engine the generated
//! code names. The input is parsed (`parse`), checked and modelled with the exact
//! engine of `ga-core` (`model`, names checked by `names`), and expanded to plain
//! arithmetic (`expand`); the tokens get the user's spans back (`tokens`). With
//! errors, every error is reported at its token and the module is still emitted with
//! stand-in types (`fallback`), so no follow-on errors hide the real ones.
#![cfg_attr(docsrs, feature(doc_cfg))]

mod expand;
mod fallback;
mod model;
mod names;
mod parse;
mod poly;
#[cfg(test)]
mod scaling;
mod tokens;

use proc_macro::TokenStream;
use std::collections::HashMap;

/// Generates a module with one struct per declared type and every product between
/// them. See the `ga` crate for the syntax and an example.
#[proc_macro]
pub fn algebra(input: TokenStream) -> TokenStream {
    let input = proc_macro2::TokenStream::from(input);
    match generate(input.clone()) {
        Ok(ts) => ts.into(),
        Err(e) => {
            let mut out = e.to_compile_error();
            out.extend(fallback::stubs(input));
            out.into()
        }
    }
}

fn generate(input: proc_macro2::TokenStream) -> syn::Result<proc_macro2::TokenStream> {
    let parsed: parse::Input = syn::parse2(input)?;
    let model = model::Model::new(parsed)?;
    let (code, _stats) = expand::Expander::new(&model).expand();
    Ok(wrap(&model, &code))
}

fn wrap(model: &model::Model, code: &str) -> proc_macro2::TokenStream {
    let body: proc_macro2::TokenStream = match code.parse() {
        Ok(ts) => ts,
        Err(e) => {
            let msg = format!("ga-macros generated invalid code (a bug; please report it): {e}");
            return quote::quote!(compile_error!(#msg););
        }
    };
    // Declared names get the span of their declaration.
    let mut spans = HashMap::new();
    spans.insert(model.marker.clone(), model.module.span());
    for t in &model.types {
        spans.insert(t.name.to_string(), t.name.span());
    }
    let body = tokens::must_use_methods(tokens::respan(body, &spans));
    let attrs = &model.attrs;
    let vis = &model.vis;
    let name = &model.module;
    let deprecated = model.deprecated.iter().map(|d| {
        let (token, note) = (&d.token, &d.note);
        let item = proc_macro2::Ident::new(&token.to_string(), proc_macro2::Span::call_site());
        // A deprecated item used at the user's token: a warning there.
        quote::quote! {
            const _: () = {
                #[deprecated(note = #note)]
                #[allow(non_upper_case_globals)]
                const #item: () = ();
                #token
            };
        }
    });
    quote::quote! {
        #(#attrs)*
        #vis mod #name {
            #![allow(clippy::all, clippy::pedantic, unused_parens)]
            #body
            #(#deprecated)*
        }
    }
}

#[cfg(test)]
mod tests;
