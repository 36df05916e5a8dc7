// The products are named as in the spec: `outer`, not `wedge`.
ga::algebra! {
    pub mod g3 {
        basis = (3, 0, 0);
        products = [geometric, wedge, sum];
        types {
            Vector = [e1, e2, e3];
        }
    }
}

fn main() {}
