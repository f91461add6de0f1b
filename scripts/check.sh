#!/usr/bin/env bash
# Exactly what CI runs: a green run here is a green CI run.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --check
cargo clippy --all-targets -- -D warnings
# The logic layer must build without the GUI.
cargo check --no-default-features --lib
# The README's test command.
cargo test
