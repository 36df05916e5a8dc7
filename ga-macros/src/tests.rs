//! Expansion-time checks: the generated size and multiply counts.

use crate::{expand, model, parse};

fn expand_str(src: &str) -> (String, expand::Stats) {
    let parsed: parse::Input = syn::parse_str(src).expect("parses");
    let m = model::Model::new(parsed).expect("valid");
    expand::Expander::new(&m).expand()
}

#[test]
fn pga_expands() {
    let (code, stats) = expand_str(
        "pub mod pga { basis = [e0 = 0, e1 = 1, e2 = 1, e3 = 1];
           types { Scalar = [1]; Vector = [e0, e1, e2, e3]; #[versor] Motor = [1, e01, e02, e03, e12, e31, e23, e0123]; } }",
    );
    assert!(code.contains("pub struct Motor"));
    assert_eq!(
        stats.multiplies["Motor geometric Motor"], 48,
        "PGA motor product"
    );
}
