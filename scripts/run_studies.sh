#!/usr/bin/env bash
# Run every study file of studies/ (or the ones named) and write its report page.
# Results go to results/studies/<study>/; the pages to results/studies/, or with --write-docs to
# docs/studies/ (the committed pages).
set -euo pipefail
cd "$(dirname "$0")/.."
usage() {
    cat <<'USAGE'
usage: scripts/run_studies.sh [--write-docs] [studies/X.toml ...]
Runs each study (default: every studies/*.toml) with `cranefmu run` on a local Dask cluster into
results/studies/<name>/ (replacing an earlier run) and writes its page with `cranefmu report`
into results/studies/, or into docs/studies/ (committed) with --write-docs. Needs dist/*.fmu,
dist/*.ssp and target/release/study_worker (./run-demo.sh builds them).
USAGE
}
pages=results/studies
files=()
for a in "$@"; do
    case "$a" in
        -h|--help) usage; exit 0 ;;
        --write-docs) pages=docs/studies ;;
        -*) echo "error: unknown option $a" >&2; usage >&2; exit 2 ;;
        *) files+=("$a") ;;
    esac
done
[ ${#files[@]} -gt 0 ] || files=(studies/*.toml)
for f in "${files[@]}"; do
    name=$(basename "$f" .toml)
    echo "== $name"
    python3 -m cranefmu run "$f" --out "results/studies/$name" --overwrite || [ $? = 3 ]   # 3: some cases failed (recorded)
    python3 -m cranefmu report "results/studies/$name" --out "$pages"
done
