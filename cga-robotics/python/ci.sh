#!/usr/bin/env bash
# The Python bindings' CI, as a release builds and a user installs them:
#   1. `maturin build --release`: one abi3 wheel (`cp39-abi3`, every CPython >= 3.9), and
#      `maturin sdist`, which must hold the crates the extension is built from;
#   2. a fresh venv with only that wheel, pytest, Pinocchio's bindings (`pin`, the
#      reference the tests compare against) and example-robot-data (whole robots' URDFs);
#   3. the pytest suite run from a directory outside the source tree, against the installed
#      wheel (checked: `cga_robotics` is imported from the venv's site-packages).
# Exits non-zero on any failure, and when pytest collects no test (its exit 5).
#
# Run from anywhere: bash cga-robotics/python/ci.sh
# Everything lives under cga-robotics/python/target (override the test venv with CGA_PY_VENV):
# build-venv (maturin), dist (the wheel and the sdist), ci-venv (the test venv); the
# extension's Rust build reuses cga-robotics/python/target between runs.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
venv="${CGA_PY_VENV:-$here/target/ci-venv}"
build_venv="$here/target/build-venv"
dist="$here/target/dist"
python="${PYTHON:-python3}"

step() { printf '\n==> %s\n' "$*"; }
fail() { echo "ci.sh: $*" >&2; exit 1; }

step "maturin in $build_venv"
rm -rf "$build_venv" "$dist"
mkdir -p "$here/target"
"$python" -m venv "$build_venv"
"$build_venv/bin/python" -m pip install --quiet --upgrade pip
"$build_venv/bin/python" -m pip install --quiet "maturin>=1.9,<2"

step "maturin build --release (the abi3 wheel)"
cd "$here"
"$build_venv/bin/maturin" build --release --out "$dist"
shopt -s nullglob
wheels=("$dist"/*.whl)
[ "${#wheels[@]}" -eq 1 ] || fail "expected one wheel in $dist, found ${#wheels[@]}"
wheel="${wheels[0]}"
case "$(basename "$wheel")" in
    cga_robotics-*-cp39-abi3-*.whl) ;;
    *) fail "the wheel $(basename "$wheel") is not an abi3 wheel for CPython >= 3.9" ;;
esac
ls -l "$wheel"

step "maturin sdist"
"$build_venv/bin/maturin" sdist --out "$dist"
sdists=("$dist"/*.tar.gz)
[ "${#sdists[@]}" -eq 1 ] || fail "expected one sdist in $dist, found ${#sdists[@]}"
sdist="${sdists[0]}"
ls -l "$sdist"
listing="$(tar tzf "$sdist")"
for member in pyproject.toml PKG-INFO cga-robotics/python/Cargo.toml \
    cga-robotics/python/src/lib.rs cga-robotics/Cargo.toml cga-robotics/src/lib.rs \
    ga-core/src/lib.rs ga-macros/src/lib.rs src/lib.rs; do
    grep -qx "cga_robotics-[^/]*/$member" <<<"$listing" || fail "the sdist lacks $member"
done

step "a fresh venv at $venv: the wheel, pytest, pin, example-robot-data"
rm -rf "$venv"
"$python" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install "$wheel" pytest pin example-robot-data

# Outside the source tree, so that nothing but the installed wheel can be imported.
outside="$(mktemp -d)"
trap 'rm -rf "$outside"' EXIT
cd "$outside"
step "the installed module"
site="$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["platlib"])')"
module="$("$venv/bin/python" -c 'import cga_robotics; print(cga_robotics.__file__)')"
echo "cga_robotics from $module"
case "$module" in
    "$site"/*) ;;
    *) fail "cga_robotics was imported from $module, not from the venv's $site" ;;
esac

step "pytest cga-robotics/python/tests (from $outside, against the wheel)"
set +e
"$venv/bin/python" -m pytest -p no:cacheprovider --rootdir "$here" "$here/tests"
status=$?
set -e
if [ "$status" -eq 5 ]; then
    fail "pytest collected no test"
fi
exit "$status"
