# Sourced by run-demo.sh and run-tests.sh: make sure a fresh machine has what the build and the
# Python harness need. Debian's libclang-dev is needed at build time by fmi-sys (bindgen).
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
    echo "== installing Python packages (requirements.txt)"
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
    echo "== installing the cranefmu Python package (pip install -e python/)"
    python3 -m pip install -q --no-deps -e python/
fi
