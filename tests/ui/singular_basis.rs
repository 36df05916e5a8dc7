// `b` is twice `a`: the declared vectors do not span the space.
ga::algebra! {
    pub mod g2 {
        orthonormal = [e1 = 1, e2 = 1];
        basis = [a = e1 + e2, b = 2 * e1 + 2 * e2];
        types {
            Vector = [a, b];
        }
    }
}

fn main() {}
