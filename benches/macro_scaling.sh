#!/usr/bin/env bash
# The build cost of `ga::algebra!` by dimension.
#
# For each case, a scratch crate holding one declaration in G(n,0,0) is rebuilt (debug,
# its dependencies already built) under /usr/bin/time -v and an address-space cap:
#
#   n = 5…8   Scalar, Vector, Bivector, Trivector and `#[versor] Even` (the whole even
#             subalgebra), and n = 8 with `Even` not a versor (the cost of `>>`);
#   n = 9, 10 Scalar, Vector, Bivector and `#[versor] Rotor = [1, bivectors]`;
#   n = 5, 8  the first case with every type `#[simd]` (the cost of the SIMD kernels).
#
# Columns: wall time and peak resident memory of the build (the largest process,
# rustc), and the tokens the macro emits (by `expansion_size_by_dimension`, an ignored
# unit test of ga-macros that expands the same declarations).
#
# Usage: benches/macro_scaling.sh [--cap BYTES] [--only N]
# Writes benches/results/macro_scaling.md. One build at a time; every build runs
# under `prlimit --as=BYTES` (default 6e9) so that a regression cannot starve the
# machine: a capped build shows as "over the cap".
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CAP=6000000000
ONLY=""
while [[ $# -gt 0 ]]; do
    case "$1" in
        --cap) CAP="$2"; shift ;;
        --only) ONLY="$2"; shift ;;
        -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
        *) echo "unknown argument: $1" >&2; exit 2 ;;
    esac
    shift
done

WORK="$ROOT/target/macro-scaling"
CRATE="$WORK/probe"
export CARGO_TARGET_DIR="$WORK/target"
mkdir -p "$CRATE/src" "$ROOT/benches/results"
cat > "$CRATE/Cargo.toml" <<EOF
[package]
name = "macro-scaling-probe"
version = "0.0.0"
edition = "2021"
publish = false

[dependencies]
ga = { package = "ga-typed", path = "$ROOT" }

[workspace]
EOF
cp "$ROOT/Cargo.lock" "$CRATE/Cargo.lock"

# The blades of grade g of G(n): `e` and the vectors' indices (`e110` is e1 ∧ e10).
blades() {
    local n=$1 g=$2 m i s out=()
    for ((m = 0; m < (1 << n); m++)); do
        s=""
        local c=0
        for ((i = 0; i < n; i++)); do
            if (( (m >> i) & 1 )); then s+="$((i + 1))"; c=$((c + 1)); fi
        done
        if (( c == g )); then out+=("e$s"); fi
    done
    local IFS=,
    echo "${out[*]}"
}

# declaration N KIND: KIND is even (versor Even), plain (Even, no versor), simd (even
# with every type #[simd]) or rotor.
declaration() {
    local n=$1 kind=$2 types even="1" g s=""
    if [[ $kind == simd ]]; then s="#[simd] "; fi
    types="${s}Scalar = [1]; ${s}Vector = [$(blades "$n" 1)]; ${s}Bivector = [$(blades "$n" 2)];"
    case "$kind" in
        even|plain|simd)
            types+=" ${s}Trivector = [$(blades "$n" 3)];"
            for ((g = 2; g <= n; g += 2)); do even+=",$(blades "$n" $g)"; done
            if [[ $kind != plain ]]; then types+=" ${s}#[versor]"; fi
            types+=" Even = [$even];"
            ;;
        rotor)
            types+=" #[versor] Rotor = [1,$(blades "$n" 2)];"
            ;;
    esac
    printf 'ga::algebra! {\n    pub mod g {\n        basis = (%s, 0, 0);\n        types { %s }\n    }\n}\n' "$n" "$types"
}

cd "$CRATE"
echo "building the dependencies once…" >&2
declaration 3 even > src/lib.rs
cargo build --quiet

echo "expansion sizes (ga-macros, ignored test)…" >&2
SIZES="$(cd "$ROOT" && cargo test --quiet -p ga-macros --lib -- --ignored expansion_size_by_dimension --nocapture 2>&1 | grep '^SIZE' || true)"

# Wall seconds and peak RSS (GB) of one rebuild, or "over the cap".
measure() {
    local log="$WORK/time.log"
    touch src/lib.rs
    if prlimit --as="$CAP" -- /usr/bin/time -v cargo build --quiet 2> "$log"; then
        local wall rss user sys
        wall=$(grep 'Elapsed (wall clock)' "$log" | awk '{print $NF}' |
            awk -F: '{ if (NF == 3) print $1 * 3600 + $2 * 60 + $3; else print $1 * 60 + $2 }')
        rss=$(grep 'Maximum resident set size' "$log" | awk '{print $NF}')
        user=$(grep 'User time (seconds)' "$log" | awk '{print $NF}')
        sys=$(grep 'System time (seconds)' "$log" | awk '{print $NF}')
        printf '%.1f s | %.1f s | %.2f GB' "$wall" "$(echo "$user + $sys" | bc -l)" "$(echo "$rss / 1048576" | bc -l)"
    else
        printf 'over the cap (%s bytes of address space) | – | –' "$CAP"
    fi
}

LOAD=$(cut -d' ' -f1 /proc/loadavg)
ROWS=()
for case in "5 even" "5 simd" "6 even" "7 even" "8 even" "8 simd" "8 plain" "9 rotor" "10 rotor"; do
    set -- $case
    n=$1 kind=$2
    if [[ -n "$ONLY" && "$ONLY" != "$n" ]]; then continue; fi
    declaration "$n" "$kind" > src/lib.rs
    echo "n = $n ($kind)…" >&2
    result=$(measure)
    case "$kind" in
        even) what="Scalar, Vector, Bivector, Trivector, \`#[versor] Even\`"; key="n=$n Even" ;;
        plain) what="the same, \`Even\` without \`#[versor]\`"; key="" ;;
        simd) what="the same, every type \`#[simd]\`"; key="n=$n Even simd" ;;
        rotor) what="Scalar, Vector, Bivector, \`#[versor] Rotor\` (1 + bivectors)"; key="n=$n Rotor" ;;
    esac
    tokens="–"
    if [[ -n "$key" ]]; then
        tokens=$(printf '%s\n' "$SIZES" | grep "SIZE $key:" | sed -E 's/^SIZE [^:]*: ([0-9]+) tokens.*/\1/' || true)
        tokens=${tokens:-–}
    fi
    ROWS+=("| $n | $what | $result | $tokens |")
done

CPU=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//' || uname -m)
MEM=$(awk '/MemTotal/ {printf "%.0f GB", $2 / 1048576}' /proc/meminfo)
OUT="$ROOT/benches/results/macro_scaling.md"
{
    echo "# Macro build cost by dimension"
    echo
    echo "Generated by \`benches/macro_scaling.sh\` on $(date -u +%Y-%m-%d) ($CPU, $(nproc) cores, $MEM;"
    echo "$(rustc --version)). A scratch crate holding one \`ga::algebra!\` declaration in G(n,0,0)"
    echo "is rebuilt in debug (dependencies built) under \`/usr/bin/time -v\` and"
    echo "\`prlimit --as=$CAP\`; peak memory is the largest process's (rustc). Tokens: the"
    echo "token trees the macro emits for the declaration (ga-macros' ignored test"
    echo "\`expansion_size_by_dimension\`). One run per case, on a machine shared with other builds"
    echo "(load average at the start: $LOAD; CPU time is user + system of the build, less"
    echo "sensitive to the load than wall time)."
    echo
    echo "| n | types | build (wall) | CPU | peak memory | tokens emitted |"
    echo "| ---: | --- | ---: | ---: | ---: | ---: |"
    printf '%s\n' "${ROWS[@]}"
    echo
    echo "Expansion by kind of item (tokens):"
    echo
    printf '%s\n' "$SIZES" | sed -E 's/^SIZE /- /'
} > "$OUT"
cat "$OUT"
