// `e21` is `e12` with the opposite sign: a type stores each blade once.
ga::algebra! {
    pub mod g3 {
        basis = (3, 0, 0);
        types {
            Bivector = [e12, e23, e21];
        }
    }
}

fn main() {}
