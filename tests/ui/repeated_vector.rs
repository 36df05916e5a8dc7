// `e11` repeats a factor: it is not a blade.
ga::algebra! {
    pub mod g3 {
        basis = (3, 0, 0);
        types {
            Bivector = [e12, e11];
        }
    }
}

fn main() {}
