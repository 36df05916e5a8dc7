// With vectors `x`, `y` and `xy`, the name `xy` reads as the vector `xy` or as
// the bivector x∧y.
ga::algebra! {
    pub mod odd_names {
        basis = [x = 1, y = 1, xy = 1];
        types {
            Things = [x, xy];
        }
    }
}

fn main() {}
