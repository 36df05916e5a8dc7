#!/usr/bin/env bash
# The compile-time cost of the typed algebra.
#
#   (a) rebuild time of a crate holding only cga-robotics' conformal `ga::algebra!`
#       declaration (its dependencies already built), debug and release;
#   (b) the expanded size of that declaration: non-empty lines of `-Zunpretty=expanded`
#       (through RUSTC_BOOTSTRAP=1, as the flag is nightly-only) after rustfmt, and the
#       multiplies of a few generated products;
#   (c) with --full: the clean build time of the whole workspace
#       (`cargo build --workspace --all-targets` into a fresh target directory, so the
#       shared target/ of other builds is left alone).
#
# Usage: benches/build_cost.sh [--full] [--runs N]
# Prints a Markdown table (and writes it to target/build-cost/build_cost.md).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FULL=0
RUNS=3
while [[ $# -gt 0 ]]; do
    case "$1" in
        --full) FULL=1 ;;
        --runs) RUNS="$2"; shift ;;
        -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
        *) echo "unknown argument: $1" >&2; exit 2 ;;
    esac
    shift
done

WORK="$ROOT/target/build-cost"
CRATE="$WORK/cga-decl"
export CARGO_TARGET_DIR="$WORK/target"
mkdir -p "$CRATE/src"

# --- the scratch crate: the algebra declaration of cga-robotics/src/cga/mod.rs, verbatim ----
SRC="$ROOT/cga-robotics/src/cga/mod.rs"
DECL="$(awk '/^ga::algebra! \{/{on=1} on{print} on && /^\}/{exit}' "$SRC")"
if [[ -z "$DECL" ]]; then
    echo "could not find the ga::algebra! block in $SRC" >&2
    exit 1
fi
cat > "$CRATE/Cargo.toml" <<EOF
[package]
name = "cga-decl"
version = "0.0.0"
edition = "2021"
publish = false

[dependencies]
ga = { package = "ga-typed", path = "$ROOT" }

[workspace]
EOF
{
    echo '//! Only the conformal algebra of cga-robotics (copied by benches/build_cost.sh).'
    echo '#![allow(missing_docs)]'
    echo "$DECL"
} > "$CRATE/src/lib.rs"
# The workspace's versions of the dependencies.
cp "$ROOT/Cargo.lock" "$CRATE/Cargo.lock"
DECL_LINES=$(printf '%s\n' "$DECL" | grep -c .)

cd "$CRATE"
now() { date +%s.%N; }
# Seconds for one rebuild of the scratch crate after touching its source.
rebuild() {
    touch src/lib.rs
    local t0 t1
    t0=$(now)
    cargo build --quiet "$@"
    t1=$(now)
    echo "$t1 - $t0" | bc -l
}
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
fmt2() { printf '%.2f' "$1"; }

echo "building the dependencies once…" >&2
cargo build --quiet
cargo build --quiet --release

declare -A MED MIN
for profile in debug release; do
    flags=()
    [[ $profile == release ]] && flags=(--release)
    times=()
    for _ in $(seq "$RUNS"); do
        times+=("$(rebuild "${flags[@]}")")
    done
    MED[$profile]=$(printf '%s\n' "${times[@]}" | median)
    MIN[$profile]=$(printf '%s\n' "${times[@]}" | sort -g | head -1)
    echo "$profile rebuilds: ${times[*]} s" >&2
done

# --- (b) the expansion ------------------------------------------------------------------------
EXPANDED="$WORK/expanded.rs"
EXP_NOTE=""
if RUSTC_BOOTSTRAP=1 cargo rustc --quiet --lib --profile=check -- -Zunpretty=expanded > "$EXPANDED" 2> "$WORK/expand.err"; then
    if rustfmt --edition 2021 "$EXPANDED" 2>> "$WORK/expand.err"; then
        :
    else
        EXP_NOTE=" (rustfmt failed: raw expansion counted)"
    fi
    EXP_LINES=$(grep -c . "$EXPANDED")
    EXP_BYTES=$(wc -c < "$EXPANDED")
else
    EXP_LINES="n/a"
    EXP_BYTES="n/a"
    EXP_NOTE=" (expansion failed: $(head -c 200 "$WORK/expand.err" | tr '\n' ' '))"
fi
IMPLS="n/a"
[[ -f "$EXPANDED" ]] && IMPLS=$(grep -c '^    impl' "$EXPANDED" || true)

# Multiplies in one generated function: the ` * ` of the impl block `impl… $1 for $2<T>` (up to
# the next impl of the generated module, indented by four after rustfmt).
mults() {
    awk -v trait="$1" -v ty="$2" '
        /^    impl/ { on = (index($0, trait) && index($0, "for " ty "<T> {")) }
        on { n += gsub(/ \* /, "&") }
        END { print n + 0 }' "$EXPANDED"
}
MM=$(mults "Geometric<Motor<T>>" "Motor")
MP=$(mults "Apply<Point<T>>" "Motor")
ML=$(mults "Apply<Line<T>>" "Motor")
PP=$(mults "Outer<Point<T>>" "Point")

# --- (c) the whole workspace ------------------------------------------------------------------
FULL_ROW=""
if [[ $FULL == 1 ]]; then
    FULL_DIR="$WORK/full"
    rm -rf "$FULL_DIR"
    cd "$ROOT"
    echo "clean build of the workspace (debug, all targets)…" >&2
    t0=$(now)
    CARGO_TARGET_DIR="$FULL_DIR" cargo build --quiet --workspace --all-targets
    t1=$(now)
    FULL_T=$(echo "$t1 - $t0" | bc -l)
    FULL_ROW="| Clean build, whole workspace (\`cargo build --workspace --all-targets\`, debug, fresh target dir, $(nproc) cores) | $(fmt2 "$FULL_T") s |"
    rm -rf "$FULL_DIR"
fi

OUT="$WORK/build_cost.md"
{
    echo "| What | Figure |"
    echo "| --- | --- |"
    echo "| Rebuild of a crate holding only the conformal \`algebra!\` (${DECL_LINES} source lines, 15 types), debug | $(fmt2 "${MED[debug]}") s (median of $RUNS; min $(fmt2 "${MIN[debug]}") s) |"
    echo "| Same, release | $(fmt2 "${MED[release]}") s (median of $RUNS; min $(fmt2 "${MIN[release]}") s) |"
    echo "| Expanded code of that declaration (\`-Zunpretty=expanded\`, rustfmt, non-empty lines)${EXP_NOTE} | ${EXP_LINES} lines, ${EXP_BYTES} bytes, ${IMPLS} impl blocks |"
    echo "| Multiplies generated: Motor × Motor / Motor >> Point / Motor >> Line / Point ∧ Point | ${MM} / ${MP} / ${ML} / ${PP} |"
    [[ -n "$FULL_ROW" ]] && echo "$FULL_ROW"
    echo
    echo "Machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores; load average at the end: $(cut -d' ' -f1-3 /proc/loadavg); $(rustc --version)."
} > "$OUT"
cat "$OUT"
