// (0, 0, 0) has no basis vectors.
ga::algebra! {
    pub mod nothing {
        basis = (0, 0, 0);
        types {
            Scalar = [1];
        }
    }
}

fn main() {}
