#!/usr/bin/env bash
# Sets up what is missing (scripts/setup.sh), builds, and runs the whole test suite:
# unit, property and learning-free sanity tests beside the code, and the CLI end-to-end
# tests in tests/ (which render with EGL and read/write datasets with Python's pyarrow).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"
# One-shot builds gain nothing from incremental caches, which double the target size.
export CARGO_INCREMENTAL="${CARGO_INCREMENTAL:-0}"
cargo build --workspace --all-targets --quiet
cargo test --workspace --quiet -- --test-threads=2
