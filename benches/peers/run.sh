#!/usr/bin/env bash
# The side-by-side harness: cga-robotics, Pinocchio (C++) and dynibo (Rust) on the paper's
# arm, a UR5 and a Franka Panda, checked against each other, then timed in one alternating
# run. Writes benches/results/peers.md.
#
#   bash benches/peers/run.sh [peer_bench options: --rounds 7 --calls 20480 --reps 5 ...]
#
# Installs what it needs: Pinocchio's headers and library from the PyPI package `pin` (with
# `cmeel-eigen` and `cmeel-urdfdom-headers`, the headers it was built with, and
# `example-robot-data` to re-check the vendored URDFs) into a venv under target/; Eigen from
# Debian's `libeigen3-dev` (apt-get, as root) only if the wheel's is missing; dynibo comes from crates.io through the `peers` feature of
# ga-benches. Both sides are compiled for the CPU target below (`-C target-cpu=native`,
# `-march=native`): the figures are for this machine's CPU only.
set -euo pipefail

cd "$(dirname "$0")/../.."
root=$(pwd)

PIN_VERSION=4.1.0
URDFDOM_HEADERS_VERSION=3.0.0
EIGEN_VERSION=3.4.1
ERD_VERSION=6.0.0
# The CPU both sides are compiled for: `native` (this machine) or, for what a default
# `cargo build --release` gives, `CPU_TARGET=x86-64 bash benches/peers/run.sh`.
CPU_TARGET=${CPU_TARGET:-native}

venv=target/peers-venv
work=target/peers
mkdir -p "$work"

# --- Pinocchio from PyPI -------------------------------------------------------------------
if ! "$venv/bin/python" -c "import importlib.metadata as m; assert m.version('pin') == '$PIN_VERSION'; m.version('cmeel-urdfdom-headers'); m.version('cmeel-eigen'); m.version('example-robot-data')" 2>/dev/null; then
  echo "== installing pin $PIN_VERSION into $venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet "pin==$PIN_VERSION" "cmeel-eigen==$EIGEN_VERSION" \
    "cmeel-urdfdom-headers==$URDFDOM_HEADERS_VERSION" "example-robot-data==$ERD_VERSION"
fi
prefix=$(find "$venv" -maxdepth 5 -type d -name cmeel.prefix | head -n 1)
if [ -z "$prefix" ] || [ ! -d "$prefix/include/pinocchio" ] || [ ! -d "$prefix/lib" ]; then
  echo "run.sh: no cmeel prefix with include/pinocchio and lib/ under $venv" >&2
  exit 1
fi
prefix=$(cd "$prefix" && pwd)

# --- Eigen ---------------------------------------------------------------------------------
eigen=""
for d in "$prefix/include/eigen3" /usr/include/eigen3; do
  if [ -f "$d/Eigen/Core" ]; then eigen=$d; break; fi
done
if [ -z "$eigen" ]; then
  echo "== installing libeigen3-dev"
  apt-get update -qq && apt-get install -y -qq libeigen3-dev
  eigen=/usr/include/eigen3
fi
eigen_version=$(grep -E '#define EIGEN_(WORLD|MAJOR|MINOR)_VERSION' "$eigen/Eigen/src/Core/util/Macros.h" |
  awk '{print $3}' | paste -sd. -)

# --- the vendored URDFs are the package's, stripped ------------------------------------------
erd_share="$prefix/share/example-robot-data"
"$venv/bin/python" benches/peers/vendor_urdfs.py "$erd_share" "$work/vendored" >/dev/null
for f in ur5.urdf panda.urdf; do
  if ! cmp -s "$work/vendored/$f" "cga-robotics/tests/data/robots/$f"; then
    echo "run.sh: cga-robotics/tests/data/robots/$f differs from example-robot-data $ERD_VERSION" \
      "stripped by benches/peers/vendor_urdfs.py" >&2
    exit 1
  fi
done

# --- the Pinocchio programs ----------------------------------------------------------------
# pinocchio_urdf parses the URDF with the wheel's libraries and is compiled like them
# (PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION, baseline x86-64); pinocchio_bench rebuilds the
# model from its text output and runs the algorithms header-only, compiled for the CPU target.
# (Two programs, not two object files: Eigen's object layout depends on the target, and the
# linker would keep one copy of each inline function for both; see pinocchio_urdf.cpp.)
exe="$work/pinocchio_bench"
flags="-std=c++17 -O3 -march=$CPU_TARGET -DNDEBUG"
common="-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
  -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
  -isystem $eigen -isystem $prefix/include"
urdf_defs="-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION -DPINOCCHIO_WITH_URDFDOM \
  -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3 -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 \
  -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0 \
  -isystem $prefix/include/urdfdom_headers -isystem $prefix/include/urdfdom"
stamp="$work/pinocchio_bench.flags"
want="$flags | $common | $urdf_defs"
if [ ! -x "$exe" ] || [ ! -x "$work/pinocchio_urdf" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ] ||
  [ -n "$(find benches/peers -name 'pinocchio_*' -newer "$exe")" ]; then
  echo "== compiling the Pinocchio programs (g++ $flags; a few minutes)"
  # shellcheck disable=SC2086
  g++ -std=c++17 -O2 -DNDEBUG $common $urdf_defs benches/peers/pinocchio_urdf.cpp \
    -o "$work/pinocchio_urdf" -L"$prefix/lib" -Wl,-rpath,"$prefix/lib" \
    -lpinocchio_parsers -lpinocchio_default -lurdfdom_model -lboost_filesystem \
    2>"$work/pinocchio_urdf.build.log" &
  urdf_job=$!
  # shellcheck disable=SC2086
  g++ $flags $common benches/peers/pinocchio_bench.cpp -o "$exe" \
    2>"$work/pinocchio_bench.build.log" || {
    tail -n 40 "$work/pinocchio_bench.build.log" >&2
    exit 1
  }
  wait "$urdf_job" || {
    tail -n 40 "$work/pinocchio_urdf.build.log" >&2
    exit 1
  }
  echo "$want" >"$stamp"
fi
pin_version=$("$exe" version)

# --- the Rust driver -----------------------------------------------------------------------
echo "== building peer_bench (release, -C target-cpu=$CPU_TARGET)"
export CARGO_TARGET_DIR="$root/target/peers-native"
RUSTFLAGS="-C target-cpu=$CPU_TARGET" \
  cargo build --release --quiet -p ga-benches --features peers --bin peer_bench
dynibo_version=$(grep -A1 '^name = "dynibo"$' Cargo.lock | sed -n 's/^version = "\(.*\)"/\1/p')

# (probes for the report header; none of them may stop the run)
cpu_model=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//' || true)
rust_cpu=$(rustc --print target-cpus | sed -n 's/.*native.*currently \([^)]*\)).*/\1/p' || true)
gcc_cpu=$(g++ -march=native -Q --help=target 2>/dev/null | awk '$1 == "-march=" {print $2}' || true)
mem=$(free -g | awk '/^Mem:/ {print $2 " GiB"}' || true)

echo "== running"
"$CARGO_TARGET_DIR/release/peer_bench" --pinocchio "$exe" --work "$work" \
  --out benches/results/peers.md \
  --meta "date=$(date -u '+%Y-%m-%d %H:%M UTC')" \
  --meta "machine=$cpu_model, $(nproc) cores, $mem" \
  --meta "CPU target=$CPU_TARGET on both sides: rustc -C target-cpu=$CPU_TARGET (${rust_cpu:-?}), g++ -march=$CPU_TARGET (${gcc_cpu:-?})" \
  --meta "versions=cga-robotics $(git describe --always --dirty 2>/dev/null || echo '?'), Pinocchio $pin_version (PyPI pin $PIN_VERSION, header-only algorithms), Eigen $eigen_version, dynibo $dynibo_version; $(rustc --version | cut -d' ' -f1-2), $(g++ --version | head -n1)" \
  "$@"
