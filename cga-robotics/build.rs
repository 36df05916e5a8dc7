//! Sets `cfg(workspace_readme)` when this crate sits in its repository, beside the workspace
//! README whose Rust examples are then its doctests (`src/lib.rs`). A packaged copy (crates.io,
//! `cargo package`) has no README there, and builds and tests without it.

use std::path::Path;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(workspace_readme)");
    println!("cargo::rerun-if-changed=build.rs");
    let Some(dir) = std::env::var_os("CARGO_MANIFEST_DIR") else {
        return;
    };
    let dir = Path::new(&dir);
    // In the repository the crate is the `cga-robotics` directory of the workspace; a packaged
    // copy is `cga-robotics-<version>`.
    let in_repository = dir.file_name().is_some_and(|name| name == "cga-robotics")
        && dir.join("../README.md").is_file()
        && dir.join("../ga-core/Cargo.toml").is_file();
    if in_repository {
        println!("cargo::rustc-cfg=workspace_readme");
    }
}
