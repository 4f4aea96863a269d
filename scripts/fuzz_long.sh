#!/usr/bin/env bash
# Long fuzzing runs (not part of run-tests.sh):
#   1. libFuzzer on the C-API layer (fuzz/fuzz_targets/capi_sequence.rs), if a nightly toolchain
#      and cargo-fuzz are available (rustup toolchain install nightly; cargo install cargo-fuzz);
#   2. the fmpy fuzzer (tests/python/test_fuzz_fmpy.py) with many sequences per FMU.
# Usage: scripts/fuzz_long.sh [seconds for libFuzzer, default 600] [fmpy sequences per FMU, default 2000]
# New corpus entries go to fuzz/work_corpus (ignored by git); the committed seeds in
# fuzz/corpus/capi_sequence are read only. Crash reproducers land in fuzz/artifacts/capi_sequence/;
# replay one with: cargo +nightly fuzz run capi_sequence fuzz/artifacts/capi_sequence/<file>
set -euo pipefail
case "${1:-}" in
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "error: unknown option $1 (usage: scripts/fuzz_long.sh [SECONDS] [SEQUENCES])" >&2; exit 2 ;;
esac
cd "$(dirname "$0")/.."
SECONDS_LIBFUZZER=${1:-600}
FMPY_SEQUENCES=${2:-2000}

if rustup toolchain list 2>/dev/null | grep -q '^nightly' && cargo fuzz --version >/dev/null 2>&1; then
    mkdir -p fuzz/work_corpus
    (cd fuzz && nice cargo +nightly fuzz run -O capi_sequence work_corpus corpus/capi_sequence -- \
        -max_total_time="$SECONDS_LIBFUZZER" -max_len=4096 -timeout=60 -rss_limit_mb=4096 -print_final_stats=1) \
        2>&1 | tee target/fuzz_capi_sequence.log | grep -E 'stat::|Done|ERROR|panicked|SUMMARY|==[0-9]+==' || true
    if grep -qE 'ERROR: libFuzzer|SUMMARY: .*Sanitizer|panicked' target/fuzz_capi_sequence.log; then
        echo "libFuzzer found a failure: see target/fuzz_capi_sequence.log and fuzz/artifacts/capi_sequence/" >&2
        exit 1
    fi
else
    echo "skipping libFuzzer: needs a nightly toolchain and cargo-fuzz" >&2
fi

CRANE_FMPY_FUZZ_SEQUENCES="$FMPY_SEQUENCES" nice python3 -m pytest tests/python/test_fuzz_fmpy.py -x -q -s
