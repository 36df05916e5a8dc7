// An orthonormal basis vector squares to 1, -1 or 0.
ga::algebra! {
    pub mod g2 {
        basis = [e1 = 2, e2 = 1];
        types {
            Vector = [e1, e2];
        }
    }
}

fn main() {}
