// A blade name that is not made of the basis vectors' names.
ga::algebra! {
    pub mod g3 {
        basis = (3, 0, 0);
        types {
            Vector = [e1, e2, f3];
        }
    }
}

fn main() {}
