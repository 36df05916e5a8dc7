use proc_macro::TokenStream;
#[proc_macro]
pub fn algebra(_input: TokenStream) -> TokenStream { TokenStream::new() }
