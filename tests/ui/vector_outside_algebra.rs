// G(3,0,0) has e1, e2, e3: `e14` names a vector it does not have.
ga::algebra! {
    pub mod g3 {
        basis = (3, 0, 0);
        types {
            Bivector = [e12, e13, e14];
        }
    }
}

fn main() {}
