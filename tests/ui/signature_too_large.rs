// The engine's tables have 4ⁿ entries: at most 10 basis vectors.
ga::algebra! {
    pub mod huge {
        basis = (8, 3, 1);
        types {
            Scalar = [1];
        }
    }
}

fn main() {}
