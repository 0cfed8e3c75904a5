#!/usr/bin/env bash
# The Python package's tests: builds it into a venv of its own (maturin, by
# `pip install ./python`), then runs pytest and the example CI runs.
# `cargo build --release` first: a test compares against the binary's run.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${VENV:-target/venv}
python3 -m venv "$VENV"
"$VENV/bin/pip" install --quiet --disable-pip-version-check maturin gymnasium numpy pytest
"$VENV/bin/pip" install --quiet --disable-pip-version-check ./python
"$VENV/bin/python" -m pytest -q python/tests
"$VENV/bin/python" examples/python/random_offsets.py --seeds 1
