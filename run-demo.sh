#!/usr/bin/env bash
# Build both seed-003 FMUs and co-simulate the auger-driller luffing scenario through them.
# Writes dist/*.fmu, results/seed003.csv, docs/seed003_luffing.png and docs/seed003_results.md.
source "$(dirname "$0")/scripts/setup.sh"
echo "== building and packaging the FMUs"
cargo run --release --bin package
echo "== seed-003 scenario: mechanics FMU + drive FMU through fmpy"
python3 scripts/demo_seed003.py "$@"
