#!/usr/bin/env bash
# Build the FMUs and co-simulate the seed-003 auger-driller luffing scenario through them.
# Writes dist/*.fmu and, into results/ (not committed), seed003.csv, seed003_luffing.png and
# seed003_results.md; with --write-docs the plot and the table go to docs/ instead. Then runs the
# seed's joint-position study (studies/seed003_joint_positions.toml) and writes its report page
# results/studies/seed003_joint_positions.html.
case "${1:-}" in
    -h|--help)
        cat <<'USAGE'
usage: ./run-demo.sh [--write-docs] [options of scripts/demo_seed003.py]
Installs what is missing (see README, "What the setup installs"), builds dist/*.fmu
(cargo run --release --bin package) and co-simulates the seed-003 luffing (300 s, Gauss-Seidel,
1 ms) through the two FMUs. Writes results/seed003.csv, results/seed003_luffing.png and
results/seed003_results.md; --write-docs writes the plot and the table to docs/ (committed files).
Then runs the seed's r1/r3/r4 +-10 % study on a local Dask cluster (results/studies/
seed003_joint_positions/results.parquet) and writes its report (results/studies/*.html).
Options of the demo script: python3 scripts/demo_seed003.py --help
USAGE
        exit 0 ;;
esac
source "$(dirname "$0")/scripts/setup.sh"
echo "== building and packaging the FMUs"
cargo run --release --bin package
echo "== seed-003 scenario: mechanics FMU + drive FMU through fmpy"
python3 scripts/demo_seed003.py "$@"
echo "== seed-003 joint-position study (r1, r3, r4 at +-10 %, Figs. 15-17) on a local Dask cluster"
cargo build --release --bin study_worker --bin ssp
cargo run --release --bin ssp >/dev/null
python3 -m cranefmu run studies/seed003_joint_positions.toml --out results/studies/seed003_joint_positions --overwrite
python3 -m cranefmu report results/studies/seed003_joint_positions --out results/studies
