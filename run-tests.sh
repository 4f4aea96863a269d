#!/usr/bin/env bash
# All tests: Rust unit and integration tests, then the FMUs through fmpy (pytest).
source "$(dirname "$0")/scripts/setup.sh"
echo "== cargo test"
cargo test --release
echo "== packaging the FMUs"
cargo run --release --bin package
echo "== SSP packages"
cargo run --release --bin ssp
echo "== pytest (fmpy)"
python3 -m pytest tests/python -q -rs "$@"
