//! The optional `serde` and `bytemuck` support of generated types
//! (`cargo test -p ga-typed --features serde,bytemuck --test features`).
#![cfg(all(feature = "serde", feature = "bytemuck"))]

ga::algebra! {
    pub mod g3 {
        basis = (3, 0, 0);
        types {
            Vector = [e1, e2, e3];
            #[versor] Rotor = [1, e12, e31, e23];
        }
    }
}

#[test]
fn serde_round_trip() {
    let r = g3::Rotor::new(0.5, -0.5, 0.5, 0.5);
    let json = serde_json::to_string(&r).unwrap();
    assert_eq!(json, r#"{"scalar":0.5,"e12":-0.5,"e31":0.5,"e23":0.5}"#);
    let back: g3::Rotor = serde_json::from_str(&json).unwrap();
    assert_eq!(back, r);
}

#[test]
fn bytemuck_casts_a_slice_of_values() {
    let vs = [
        g3::Vector::new(1.0f32, 2.0, 3.0),
        g3::Vector::new(4.0, 5.0, 6.0),
    ];
    let flat: &[f32] = bytemuck::cast_slice(&vs);
    assert_eq!(flat, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
}
