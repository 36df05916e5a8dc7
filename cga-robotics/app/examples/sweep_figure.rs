//! The table and the figure of several `sweep.csv` files together (e.g. sweeps of different
//! controllers over the same draws): `sweep.png` and `sweep.svg` into the output folder, the
//! table on standard output.
//!
//! ```text
//! cargo run --release -p cga-arm --example sweep_figure -- OUT_DIR a/sweep.csv b/sweep.csv
//! ```

use cga_arm::sweep::{read_sweep_csv, sweep_table, write_sweep_plot};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1).map(PathBuf::from);
    let out = args
        .next()
        .ok_or("usage: sweep_figure OUT_DIR SWEEP.csv…")?;
    let mut rows = Vec::new();
    for path in args {
        rows.extend(read_sweep_csv(&path)?);
    }
    std::fs::create_dir_all(&out)?;
    for f in write_sweep_plot(&out, &rows)? {
        eprintln!("wrote {}", f.display());
    }
    print!("{}", sweep_table(&rows));
    Ok(())
}
