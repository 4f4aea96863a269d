#!/usr/bin/env bash
# All tests: Rust unit and integration tests, then the FMUs through fmpy (pytest).
case "${1:-}" in
    -h|--help)
        cat <<'USAGE'
usage: ./run-tests.sh [pytest options, e.g. -k docs_blocks]
Installs what is missing (see README, "What the setup installs"), then runs
cargo test --release, builds dist/*.fmu and dist/*.ssp, and runs pytest tests/python
(the extra arguments go to pytest). Writes only ignored folders (target/, dist/, results/).
USAGE
        exit 0 ;;
esac
CRANE_SETUP_TESTS=1 source "$(dirname "$0")/scripts/setup.sh"
echo "== building the library and the tools (the packaging tests package the built library)"
cargo build --release
echo "== cargo test"
cargo test --release
echo "== packaging the FMUs"
cargo run --release --bin package
echo "== SSP packages"
cargo run --release --bin ssp
echo "== pytest (fmpy)"
python3 -m pytest tests/python -q -rs "$@"
