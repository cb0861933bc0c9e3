#!/usr/bin/env bash
# CI of the Python package: build it into a fresh virtual environment with the one install
# command of the docs, then run its tests. Called by .ci/run after the Rust tests (the
# robosoccer binary of target/release is the reference the report test compares with).
set -euo pipefail
cd "$(dirname "$0")/../.."

# Debian's python3 makes virtual environments only with its venv package (ensurepip).
if ! python3 -c "import ensurepip, venv" >/dev/null 2>&1; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-venv python3-pip >/dev/null
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 -m venv "$tmp/venv"
# The build backend calls the venv's maturin by name.
export PATH="$tmp/venv/bin:$PATH"
pip=("$tmp/venv/bin/pip" install -q --disable-pip-version-check)
# The tools, pinned; the build itself downloads nothing else (no build isolation).
"${pip[@]}" maturin==1.16.0 gymnasium==1.4.0 pettingzoo==1.27.0 numpy==2.4.6 pytest==9.1.1
"${pip[@]}" --no-build-isolation ./crates/python

status=0
ROBOSOCCER_BIN="$PWD/target/release/robosoccer" "$tmp/venv/bin/python" -m pytest \
  crates/python/tests -q -rs -p no:cacheprovider || status=$?
if [ "$status" -eq 5 ]; then
  echo "python: pytest collected no tests" >&2
fi
exit "$status"
