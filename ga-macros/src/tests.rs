//! Expansion-time checks: multiply counts of the generated products and the size of
//! the generated code (printed with `--nocapture`; the README quotes them).

use crate::{expand, model, parse};

fn expand_str(src: &str) -> (model::Model, String, expand::Stats) {
    let parsed: parse::Input = syn::parse_str(src).expect("parses");
    let m = model::Model::new(parsed).expect("valid");
    let (code, stats) = expand::Expander::new(&m).expand();
    (m, code, stats)
}

/// The `ga::algebra! { … }` body of a source file (the first invocation).
fn declaration(path: &str) -> String {
    let text = std::fs::read_to_string(path).expect("declaration file");
    let start =
        text.find("ga::algebra! {").expect("an algebra! invocation") + "ga::algebra! {".len();
    let mut depth = 1;
    for (i, c) in text[start..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return text[start..start + i].to_string();
                }
            }
            _ => {}
        }
    }
    panic!("unbalanced braces in {path}");
}

/// Lines of the expansion after rustfmt (`None` if rustfmt is not installed).
fn formatted_lines(code: &str, name: &str) -> Option<usize> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/expanded");
    std::fs::create_dir_all(&dir).ok()?;
    let file = dir.join(format!("{name}.rs"));
    std::fs::write(&file, code).ok()?;
    let status = std::process::Command::new("rustfmt")
        .arg("--edition=2021")
        .arg(&file)
        .status()
        .ok()?;
    if !status.success() {
        return None;
    }
    let text = std::fs::read_to_string(&file).ok()?;
    Some(text.lines().filter(|l| !l.trim().is_empty()).count())
}

#[test]
fn pga_motor_product_is_48_multiplies() {
    let (_, code, stats) = expand_str(
        "pub mod pga { basis = [e0 = 0, e1 = 1, e2 = 1, e3 = 1];
           types { Scalar = [1]; Vector = [e0, e1, e2, e3]; #[versor] Motor = [1, e01, e02, e03, e12, e31, e23, e0123]; } }",
    );
    assert!(code.contains("pub struct Motor"));
    assert_eq!(
        stats.multiplies["Motor geometric Motor"], 48,
        "PGA motor product"
    );
}

#[test]
fn conformal_algebra_counts_and_size() {
    let null = declaration(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../cga-robotics/src/cga/mod.rs"
    ));
    let ortho = declaration(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../cga-robotics/src/cga/orthonormal.rs"
    ));
    let t = std::time::Instant::now();
    let (m, code, stats) = expand_str(&null);
    let expand_time = t.elapsed();
    let (_, ocode, ostats) = expand_str(&ortho);
    let mm = stats.multiplies["Motor geometric Motor"];
    let omm = ostats.multiplies["Motor geometric Motor"];
    assert_eq!(
        mm, 48,
        "null-basis motor∘motor is the dual-quaternion product"
    );
    let lines = formatted_lines(&code, "cga_null");
    let olines = formatted_lines(&ocode, "cga_orthonormal");
    eprintln!(
        "null basis: {} types, expansion {:.0} ms, {} bytes, {:?} formatted lines",
        m.types.len(),
        expand_time.as_secs_f64() * 1e3,
        code.len(),
        lines
    );
    eprintln!(
        "orthonormal basis: {} bytes, {:?} formatted lines",
        ocode.len(),
        olines
    );
    for key in [
        "Motor geometric Motor",
        "Motor apply Point",
        "Motor apply Line",
        "Rotor geometric Rotor",
        "Point outer Point",
        "Line commutator Line",
    ] {
        eprintln!("  {key}: {} multiplies (null)", stats.multiplies[key]);
    }
    eprintln!("  Motor geometric Motor: {omm} multiplies (orthonormal)");
    eprintln!(
        "  Motor apply Vector: {} multiplies (orthonormal)",
        ostats.multiplies["Motor apply Vector"]
    );
    assert!(omm > mm, "the orthonormal motor has more components");
}

#[test]
fn simd_only_where_asked() {
    let decl = |simd: &str| {
        format!(
            "pub mod pga {{ basis = [e0 = 0, e1 = 1, e2 = 1, e3 = 1];
               types {{ Scalar = [1]; Point = [e123, e032, e013, e021];
                 {simd} #[versor] Motor = [1, e01, e02, e03, e12, e31, e23, e0123]; }} }}"
        )
    };
    let (_, plain, _) = expand_str(&decl(""));
    assert!(!plain.contains("__simd") && !plain.contains("align(16)"));
    let (m, code, _) = expand_str(&decl("#[simd]"));
    // The quaternion split: the rotation subgroup (1, e12, e31, e23), whose products
    // never meet the degenerate e0, and its coset through e01.
    let motor = &m.types[2];
    let order: Vec<&str> = motor
        .lanes
        .iter()
        .map(|&j| motor.blades[j].field.as_str())
        .collect();
    assert_eq!(
        order,
        ["scalar", "e12", "e31", "e23", "e01", "e02", "e03", "e0123"]
    );
    assert_eq!(code.matches("#[repr(C, align(16))]").count(), 1);
    // Motor ∘ Motor has kernels; not Motor ∘ Point (Point is not `#[simd]`), nor `>>`
    // (the scalar closed form is faster).
    for k in [
        "fn geometric_Motor_Motor_f32",
        "fn geometric_Motor_Motor_f64",
    ] {
        assert!(code.contains(k), "{k}");
    }
    assert!(!code.contains("fn geometric_Motor_Point") && !code.contains("fn apply_"));
    // Without FMA the SSE kernel is four multiplies per output group per left group:
    // 12 multiply-adds for 48 terms, all lanes full.
    let kernel = code
        .lines()
        .find(|l| l.contains("fn geometric_Motor_Motor_f32") && l.contains("load_ps"))
        .expect("the SSE kernel");
    assert_eq!(
        kernel.matches("mul_ps(").count() + kernel.matches("madd_ps(").count(),
        12
    );
}
