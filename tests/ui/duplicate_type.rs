// Two types with one name.
ga::algebra! {
    pub mod g3 {
        basis = (3, 0, 0);
        types {
            Vector = [e1, e2, e3];
            Bivector = [e12, e13, e23];
            Vector = [e1, e2];
        }
    }
}

fn main() {}
