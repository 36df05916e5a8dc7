//! Expansion-time checks of the versor rules and of the expansion's size: which
//! pairs get `>>` in the conformal algebra of `cga-robotics`, and how the emitted
//! code grows with the dimension (token counts by kind, printed with `--nocapture`;
//! `benches/macro_scaling.sh` runs the ignored test for its table).

use crate::{expand, model, parse};
use std::collections::BTreeMap;

fn expand_str(src: &str) -> (model::Model, String, expand::Stats) {
    let parsed: parse::Input = syn::parse_str(src).expect("parses");
    let m = model::Model::new(parsed).expect("valid");
    let (code, stats) = expand::Expander::new(&m).expand();
    (m, code, stats)
}

/// The `(versor, type)` pairs with `>>`, read from the generated `APPLIES_TO` lists.
fn applies(code: &str) -> Vec<(String, Vec<String>)> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find("impl<T> ") {
        rest = &rest[i + "impl<T> ".len()..];
        let name = rest[..rest.find('<').unwrap_or(0)].to_string();
        let Some(j) = rest.find("APPLIES_TO: &'static [&'static str] = &[") else {
            break;
        };
        let after = &rest[j + "APPLIES_TO: &'static [&'static str] = &[".len()..];
        let list = &after[..after.find(']').unwrap_or(0)];
        let types = list
            .split(',')
            .map(|s| s.trim().trim_matches('"').to_string())
            .filter(|s| !s.is_empty())
            .collect();
        out.push((name, types));
    }
    out
}

#[test]
fn conformal_pairs_with_shr() {
    let src = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../cga-robotics/src/cga/mod.rs"
    ))
    .expect("cga declaration");
    let start = src.find("ga::algebra! {").expect("invocation") + "ga::algebra! {".len();
    let end = src[start..].find("\n}\n").expect("end") + start;
    let (_, code, stats) = expand_str(&src[start..end]);
    let table = applies(&code);
    for (v, types) in &table {
        eprintln!("{v} >> {}", types.join(", "));
    }
    let get = |v: &str| -> Vec<&str> {
        table
            .iter()
            .find(|(n, _)| n == v)
            .map(|(_, t)| t.iter().map(String::as_str).collect())
            .unwrap_or_default()
    };
    let every = [
        "Scalar",
        "Point",
        "DualSphere",
        "DualPlane",
        "FlatPoint",
        "Line",
        "PointPair",
        "Circle",
        "Sphere",
        "Pseudoscalar",
        "Translator",
        "Motor",
        "EvenVersor",
        "OddVersor",
    ];
    for t in every {
        assert!(get("Motor").contains(&t), "Motor >> {t}");
    }
    assert!(!get("Motor").contains(&"Rotor"), "Motor >> Rotor is lossy");
    for t in [
        "Point",
        "Line",
        "Circle",
        "Sphere",
        "PointPair",
        "FlatPoint",
        "Rotor",
        "Motor",
    ] {
        assert!(get("Rotor").contains(&t), "Rotor >> {t}");
    }
    for t in [
        "Point",
        "Line",
        "DualPlane",
        "FlatPoint",
        "Translator",
        "Motor",
    ] {
        assert!(get("Translator").contains(&t), "Translator >> {t}");
    }
    assert!(!get("Translator").contains(&"Rotor"));
    for key in ["Motor apply Point", "Motor apply Line", "Motor apply Motor"] {
        eprintln!("  {key}: {} multiplies", stats.multiplies[key]);
    }
    assert!(stats.multiplies["Motor apply Point"] <= 61);
    // The orthonormal-basis algebra: its versor types are looser (the translator's
    // blades span rotations in the e1–e4 plane too), so they keep fewer pairs.
    let src = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../cga-robotics/src/cga/orthonormal.rs"
    ))
    .expect("orthonormal declaration");
    let start = src.find("ga::algebra! {").expect("invocation") + "ga::algebra! {".len();
    let end = src[start..].find("\n}\n").expect("end") + start;
    let (_, ocode, _) = expand_str(&src[start..end]);
    for (v, types) in applies(&ocode) {
        eprintln!("orthonormal: {v} >> {}", types.join(", "));
    }
    for line in ocode.lines().filter(|l| l.contains("Not closed")) {
        eprintln!("orthonormal: {line}");
    }
    assert!(stats.multiplies["Motor apply Line"] <= 74);
}

/// The emitted code by kind of item: bytes and tokens.
fn sizes(code: &str) -> BTreeMap<&'static str, (usize, usize)> {
    let mut out: BTreeMap<&'static str, (usize, usize)> = BTreeMap::new();
    for line in code.lines() {
        let kind = if line.contains("::Apply<") && line.starts_with("impl") {
            "apply"
        } else if line.starts_with("impl<T: ") && line.contains("::core::ops::Add<")
            || line.contains("::core::ops::Sub<")
        {
            "sums"
        } else if line.starts_with("impl<T: ") && line.contains(" From<") {
            "widening"
        } else if line.starts_with("impl<T: ") && line.contains("::core::ops::") {
            "operators"
        } else if line.starts_with("impl<T: ") && line.contains("> for ") {
            "products"
        } else {
            "types and the rest"
        };
        let tokens = tokens(line);
        let e = out.entry(kind).or_default();
        e.0 += line.len();
        e.1 += tokens;
    }
    out
}

/// Token trees of a line of source (lexed alone; 0 if it does not lex).
fn tokens(text: &str) -> usize {
    fn count(ts: proc_macro2::TokenStream) -> usize {
        ts.into_iter()
            .map(|t| match t {
                proc_macro2::TokenTree::Group(g) => 2 + count(g.stream()),
                _ => 1,
            })
            .sum()
    }
    text.parse::<proc_macro2::TokenStream>().map_or(0, count)
}

/// The declaration of `benches/macro_scaling.sh`: G(n,0,0) with Scalar, Vector,
/// Bivector, Trivector and a versor type (`Even`: the whole even subalgebra, or
/// `Rotor`: scalar and bivectors), every type `#[simd]` if `simd`.
pub fn scaling_declaration(n: usize, versor: &str, trivector: bool, simd: bool) -> String {
    let names = |g: usize| -> Vec<String> {
        (0usize..1 << n)
            .filter(|m| m.count_ones() as usize == g)
            .map(|m| {
                let mut s = "e".to_string();
                for i in 0..n {
                    if m & (1 << i) != 0 {
                        s += &format!("{}", i + 1);
                    }
                }
                s
            })
            .collect()
    };
    let mut types = format!(
        "Scalar = [1]; Vector = [{}]; Bivector = [{}];",
        names(1).join(", "),
        names(2).join(", ")
    );
    if trivector {
        types += &format!(" Trivector = [{}];", names(3).join(", "));
    }
    let mut blades = vec!["1".to_string()];
    match versor {
        "Even" => {
            for g in (2..=n).step_by(2) {
                blades.extend(names(g));
            }
        }
        _ => blades.extend(names(2)),
    }
    types += &format!(" #[versor] {versor} = [{}];", blades.join(", "));
    if simd {
        types = types
            .split("; ")
            .map(|t| format!("#[simd] {t}"))
            .collect::<Vec<_>>()
            .join("; ");
    }
    format!("pub mod g {{ basis = ({n}, 0, 0); types {{ {types} }} }}")
}

#[test]
#[ignore = "prints the expansion's size by dimension (benches/macro_scaling.sh)"]
fn expansion_size_by_dimension() {
    for (n, versor, tri, simd) in [
        (5, "Even", true, false),
        (5, "Even", true, true),
        (6, "Even", true, false),
        (7, "Even", true, false),
        (8, "Even", true, false),
        (8, "Even", true, true),
        (9, "Rotor", false, false),
        (10, "Rotor", false, false),
    ] {
        let t = std::time::Instant::now();
        let (_, code, stats) = expand_str(&scaling_declaration(n, versor, tri, simd));
        let ms = t.elapsed().as_secs_f64() * 1e3;
        let s = sizes(&code);
        let total: usize = s.values().map(|v| v.1).sum();
        let parts: Vec<String> = s.iter().map(|(k, v)| format!("{k} {}", v.1)).collect();
        let simd = if simd { " simd" } else { "" };
        eprintln!(
            "SIZE n={n} {versor}{simd}: {total} tokens, {} bytes, expansion {ms:.0} ms; {}; {versor} apply {versor}: {} multiplies",
            code.len(),
            parts.join(", "),
            stats.multiplies[&format!("{versor} apply {versor}")]
        );
    }
}
