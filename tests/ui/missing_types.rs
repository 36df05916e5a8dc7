// Without a `types { … }` block there is nothing to generate.
ga::algebra! {
    pub mod g3 {
        basis = (3, 0, 0);
    }
}

fn main() {}
