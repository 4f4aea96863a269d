# Sourced by run-demo.sh and run-tests.sh: make sure a fresh machine has what the build and the
# Python harness need, installing only what is missing and saying where (README, "What the setup
# installs", lists it with the commands that undo it):
#   apt (as root only): libclang-dev (bindgen in fmi-sys, build time), valgrind (memcheck test);
#   pip into the interpreter `python3` runs (a venv if one is active, else its site-packages):
#     the packages of requirements.txt, and this checkout's python/ as the editable package cranefmu.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

if ! ls /usr/lib/llvm-*/lib/libclang*.so* >/dev/null 2>&1 && ! ls /usr/lib/x86_64-linux-gnu/libclang-*.so* >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        echo "== installing libclang-dev (needed by bindgen in fmi-sys)"
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libclang-dev valgrind >/dev/null
    else
        echo "error: libclang is missing; install it (Debian: sudo apt-get install libclang-dev)" >&2
        exit 1
    fi
fi

if ! command -v valgrind >/dev/null && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "== installing valgrind (memcheck test)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq valgrind >/dev/null
fi

if ! python3 -c "import fmpy, numpy, scipy, matplotlib, pytest, pythonfmu, libcosimpy, dask.distributed, pyarrow, SALib, tqdm" >/dev/null 2>&1; then
    echo "== installing Python packages (requirements.txt) with pip into $(python3 -c 'import sys; print(sys.prefix)')"
    if ! python3 -m pip install -q -r requirements.txt; then
        # libcosimpy ships a prebuilt libcosim for a few platforms only. Under CI=true a missing
        # third-party tool is a failure (its tests fail too, see tests/python/libcosim_helpers.py);
        # on a developer machine its tests are skipped with the reason (pytest -rs), so
        # everything else must still install.
        case "${CI:-}" in
            true|TRUE|True|1|yes)
                echo "error: pip install -r requirements.txt failed under CI=true; not dropping libcosimpy" >&2
                exit 1 ;;
        esac
        echo "warning: pip install -r requirements.txt failed; retrying without libcosimpy" >&2
        grep -v '^libcosimpy' requirements.txt > /tmp/crane_fmu_requirements.txt
        python3 -m pip install -q -r /tmp/crane_fmu_requirements.txt
    fi
fi

# The project's own Python package (python/cranefmu: masters, studies on Dask, reports; command
# `cranefmu`), installed editable so that it runs from this checkout's sources.
if ! python3 -c "import cranefmu, sys; sys.exit(0 if cranefmu.__file__.startswith('$ROOT/') else 1)" >/dev/null 2>&1; then
    echo "== installing the cranefmu Python package (pip install -e python/) into $(python3 -c 'import sys; print(sys.prefix)')"
    python3 -m pip install -q --no-deps -e python/
fi

# The report tests load the study pages in headless Chromium (Debian's chromium); only the test
# command needs it (run-tests.sh sets CRANE_SETUP_TESTS=1).
if [ "${CRANE_SETUP_TESTS:-0}" = 1 ] && ! command -v chromium >/dev/null; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        echo "== installing chromium (headless browser check of the study reports)"
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
    else
        echo "warning: chromium is missing (sudo apt-get install chromium); the report browser tests will be skipped" >&2
    fi
fi
# Windows binaries (binaries/win64 in every .fmu, issue 15): the Rust target x86_64-pc-windows-gnu
# and Debian's MinGW-w64 cross compiler; Debian's wine64 runs the Windows builds in the tests
# (tests/python/test_wine.py); fmu-manipulation-toolbox (requirements.txt) builds the one-FMU
# containers. Under CI everything must be there: a missing piece is installed or the run fails.
if command -v rustup >/dev/null && ! rustup target list --installed 2>/dev/null | grep -qx x86_64-pc-windows-gnu; then
    echo "== installing the Rust target x86_64-pc-windows-gnu (win64 FMU binaries)"
    rustup target add x86_64-pc-windows-gnu >/dev/null 2>&1 || echo "warning: rustup target add x86_64-pc-windows-gnu failed" >&2
fi
need_deb=()
command -v x86_64-w64-mingw32-gcc >/dev/null || need_deb+=(gcc-mingw-w64-x86-64)
[ -x /usr/lib/wine/wine64 ] || command -v wine64 >/dev/null || need_deb+=(wine64)
if [ ${#need_deb[@]} -gt 0 ]; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        echo "== installing ${need_deb[*]} (win64 cross build, Wine tests)"
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need_deb[@]}" >/dev/null
    else
        echo "warning: ${need_deb[*]} missing (Debian: sudo apt-get install ${need_deb[*]}); package with --host-only" >&2
    fi
fi
if ! command -v fmucontainer >/dev/null; then
    echo "== installing fmu-manipulation-toolbox (one-FMU containers)"
    python3 -m pip install -q "fmu-manipulation-toolbox>=1.8"
fi
