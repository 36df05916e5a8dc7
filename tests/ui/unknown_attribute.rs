// A type takes doc comments, `#[versor]` and `#[simd]` only.
ga::algebra! {
    pub mod g3 {
        basis = (3, 0, 0);
        types {
            /// A rotor.
            #[rotor]
            Rotor = [1, e12, e13, e23];
        }
    }
}

fn main() {}
