#!/usr/bin/env bash
# The browser test of a run's view.html: installs Debian's chromium when it is missing
# (apt-get, as root), then opens RUN_DIR/view.html headless and checks it (check_view.py:
# no console error, the tool drawn where run.csv puts it at t = 0 and t = 5 s, the frames
# differ). Usage: bash cga-robotics/app/browser/run.sh RUN_DIR [--screenshots DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ $# -lt 1 ]; then
  echo "usage: $0 RUN_DIR [--screenshots DIR]" >&2
  exit 2
fi
if ! command -v chromium >/dev/null 2>&1; then
  echo "chromium is missing: installing Debian's package"
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y chromium
fi
python3 "$here/check_view.py" "$@"
