#!/usr/bin/env bash
# Writes the golden robust-statistics cases (tests/data/peer/robust/) from the
# independent numpy implementation bench/peer/robust.py, on ship-outliers trials:
#   bash scripts/golden_robust.sh        (needs python3 with numpy)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --quiet
out=tests/data/peer/robust
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
case_of() { # seed, reference ("" for the default), order, window, name
    local seed="$1" reference="$2" order="$3" window="$4" name="$5"
    local dir="$work/seed$seed"
    [ -d "$dir" ] || target/debug/boresight simulate ship-outliers --seed "$seed" --out "$dir" >/dev/null 2>&1
    local flags=(--order "$order" --window "$window")
    [ -n "$reference" ] && flags+=(--reference "$reference")
    local shown="--order $order --window $window"
    [ -n "$reference" ] && shown="--reference $reference $shown"
    local files=("$dir"/*.csv)
    { echo "# python3 bench/peer/robust.py <boresight simulate ship-outliers --seed $seed>/*.csv $shown"
      (cd bench/peer && python3 robust.py "${files[@]}" "${flags[@]}"); } > "$out/$name.csv"
    { echo "# python3 bench/peer/robust.py <boresight simulate ship-outliers --seed $seed>/*.csv $shown --residuals${6:+, excluded rows only}"
      (cd bench/peer && python3 robust.py "${files[@]}" "${flags[@]}" --residuals) | if [ -n "${6:-}" ]; then awk 'NR == 1 || /,true$/'; else cat; fi; } > "$out/$name-${6:-residuals}.csv"
}
case_of 1 eo 7 40 ship-outliers-seed1-L7-W40-eo
case_of 2 eo 7 40 ship-outliers-seed2-L7-W40-eo excluded
case_of 3 "" 5 25 ship-outliers-seed3-L5-W25 excluded
case_of 4 "" 7 40 ship-outliers-seed4-L7-W40 excluded
echo "wrote $out"
