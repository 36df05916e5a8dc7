#!/usr/bin/env bash
# The release checks, called by .ci/run:
#   1. `cargo package --workspace`: every publishable package (ga-core, ga-macros, ga-typed,
#      cga-robotics, cga-arm) packed into its .crate and built from it (the internal
#      dependencies resolved from the other .crates, as crates.io would);
#   2. `cargo publish --workspace --dry-run`: what crates.io checks before an upload (nothing
#      is uploaded; the build from the .crates is step 1's);
#   3. the size of every .crate, which must stay under 1 MiB (compressed, as uploaded);
#   4. the documentation docs.rs builds, with every feature and rustdoc warnings as errors.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

# The publishable packages: every member but the benchmarks (`publish = false`).
packages=(ga-core ga-macros ga-typed cga-robotics cga-arm)
limit=$((1024 * 1024))

step "cargo package --workspace --exclude ga-benches (each package built from its .crate)"
cargo package --workspace --exclude ga-benches

step "cargo publish --workspace --dry-run"
cargo publish --workspace --dry-run --no-verify

step "package sizes (limit: 1 MiB compressed)"
version="$(sed -n 's/^version = "\(.*\)"$/\1/p' Cargo.toml | head -n 1)"
too_big=0
printf '%-14s %12s %12s %7s\n' package compressed "tar size" files
for p in "${packages[@]}"; do
    crate="target/package/$p-$version.crate"
    [ -f "$crate" ] || { echo "no $crate: was $p packaged?" >&2; exit 1; }
    bytes="$(wc -c <"$crate")"
    unpacked="$(gzip -dc "$crate" | wc -c)"
    files="$(tar tzf "$crate" | grep -vc '/$')"
    printf '%-14s %9d kB %9d kB %7d\n' "$p" $((bytes / 1000)) $((unpacked / 1000)) "$files"
    if [ "$bytes" -ge "$limit" ]; then
        echo "$p: $crate is $bytes bytes, over the 1 MiB limit: exclude what the crate does not need" >&2
        too_big=1
    fi
done
[ "$too_big" -eq 0 ] || exit 1

step "RUSTDOCFLAGS=\"-D warnings\" cargo doc --no-deps --all-features (the published packages)"
doc_args=()
for p in "${packages[@]}"; do doc_args+=(-p "$p"); done
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --all-features "${doc_args[@]}"
