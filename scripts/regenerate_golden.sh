#!/usr/bin/env bash
# Regenerates every golden table in tests/data/peer/ from the independent numpy/scipy
# implementations in bench/peer/, on trials `boresight simulate` writes:
#
#   pip install -r bench/peer/requirements.txt
#   bash scripts/regenerate_golden.sh
#
# then `git diff tests/data` shows what changed. Each file's first line is the command
# that made it:
#   tests/data/peer/*.csv                  bench/peer/analyze.py (results tables, and the
#                                          ship-partial residuals of eo and surv)
#   tests/data/peer/calibrated/            bench/peer/calibrated.py (method §9)
#   tests/data/peer/error_model/           bench/peer/error_model.py (method §10; the
#                                          `-partial` trial has every 17th fcr range rate
#                                          emptied, as tests/it/pipeline.rs's golden_trial)
#   tests/data/peer/robust/                bench/peer/robust.py (method §10.9)
#   tests/data/peer/truth/truth-tracks.golden.csv
#                                          bench/peer/truth.py on the other files of that
#                                          folder, which are inputs, not regenerated
# Not golden tables, so not written here: tests/data/bad/ (damaged inputs, each with the
# error it must give in expected.tsv, written by hand); scripts/table1.py prints the
# README's Table 1.
#
# Run on the committed tree (numpy 2.4.6, scipy 1.17.1, Python 3.11), it rewrites byte
# for byte the robust tables, the ship-partial ones and the truth tracks (12 files).
# The other 19 differ in their last digits, about 1e-12 relative, far inside the 1e-9
# the tests hold them to: the results tables of ship-trial and paper-set1/2, and every
# calibrated and error-model table. They were made on 2026-12-13, and the simulator's
# trials have moved in their last digits since (the peers have not: analyze.py as it
# was then gives today's table from today's paper-set1 trial); they are kept as made.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --quiet --bin boresight
boresight="$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')/debug/boresight"
peer="$PWD/bench/peer"
data="$PWD/tests/data/peer"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# The folder of a simulated trial, written once: trial SCENARIO SEED
trial() {
    local dir="$work/$1-seed$2"
    [ -d "$dir" ] || "$boresight" simulate "$1" --seed "$2" --out "$dir" >/dev/null 2>&1
    echo "$dir"
}

# The comment line, then the peer's output: golden FILE "COMMENT" SCRIPT ARGS...
golden() {
    local file="$1" comment="$2"
    shift 2
    { echo "# $comment"; (cd "$peer" && python3 "$@"); } > "$file"
}

# Results tables: analyze.py.
for case in "ship-trial 1 7 40" "ship-trial 1 5 25" "ship-trial 2 3 12" "ship-partial 1 7 40" \
    "ship-partial 2 5 25" "paper-set1 1 7 40" "paper-set2 3 9 50"; do
    read -r scenario seed order window <<< "$case"
    dir="$(trial "$scenario" "$seed")"
    golden "$data/$scenario-seed$seed-L$order-W$window.csv" \
        "python3 bench/peer/analyze.py <boresight simulate $scenario --seed $seed>/*.csv --order $order --window $window" \
        analyze.py "$dir"/*.csv --order "$order" --window "$window"
done
# method §12's residuals of the partial sensors (the header and their rows).
dir="$(trial ship-partial 1)"
{ echo "# python3 bench/peer/analyze.py <boresight simulate ship-partial --seed 1>/*.csv --residuals, rows of eo and surv"
  (cd "$peer" && python3 analyze.py "$dir"/*.csv --residuals) | awk -F, 'NR == 1 || $3 == "eo" || $3 == "surv"'; } \
    > "$data/ship-partial-seed1-L7-W40-residuals.csv"

# Calibrated tables: calibrated.py.
for case in "paper-set1 1 7 40" "paper-set1 2 5 8" "paper-set2 3 9 50" "ship-trial 1 5 25" \
    "ship-trial 1 7 40" "ship-trial 2 3 12"; do
    read -r scenario seed order window <<< "$case"
    dir="$(trial "$scenario" "$seed")"
    golden "$data/calibrated/$scenario-seed$seed-L$order-W$window.csv" \
        "python3 bench/peer/calibrated.py <boresight simulate $scenario --seed $seed> --order $order --window $window" \
        calibrated.py "$dir"/*.csv --order "$order" --window "$window"
done

# Error-model tables and range_rate rows: error_model.py.
for case in "paper-set1 1 7 40" "ship-rates 1 7 40" "ship-rates 3 5 25" "ship-rates 4 9 60" \
    "ship-trial 1 7 40"; do
    read -r scenario seed order window <<< "$case"
    dir="$(trial "$scenario" "$seed")"
    golden "$data/error_model/$scenario-seed$seed-L$order-W$window.csv" \
        "python3 bench/peer/error_model.py <boresight simulate $scenario --seed $seed> --order $order --window $window" \
        error_model.py "$dir"/*.csv --order "$order" --window "$window"
done
dir="$(trial ship-rates 1)"
golden "$data/error_model/ship-rates-seed1-L7-W40.range_rate_rows" \
    "python3 bench/peer/error_model.py <boresight simulate ship-rates --seed 1> --range-rate-rows" \
    error_model.py "$dir"/*.csv --range-rate-rows
# The reference without complete range rates: every 17th data row of fcr.csv loses its
# last field (method §10.3).
partial="$work/ship-rates-seed2-partial"
cp -r "$(trial ship-rates 2)" "$partial"
awk 'NR > 1 && (NR - 2) % 17 == 0 { sub(/[^,]*$/, "") } { print }' "$(trial ship-rates 2)/fcr.csv" > "$partial/fcr.csv"
what="<boresight simulate ship-rates --seed 2, every 17th fcr range rate emptied>"
golden "$data/error_model/ship-rates-seed2-L7-W40-partial.csv" \
    "python3 bench/peer/error_model.py $what --order 7 --window 40" \
    error_model.py "$partial"/*.csv --order 7 --window 40
golden "$data/error_model/ship-rates-seed2-L7-W40-partial.range_rate_rows" \
    "python3 bench/peer/error_model.py $what --range-rate-rows" \
    error_model.py "$partial"/*.csv --range-rate-rows

# Robust statistics: robust.py on ship-outliers trials, the results table and the
# residuals (all of them, or the excluded rows only).
robust() { # seed, reference ("" for the default), order, window, name, residuals file suffix
    local seed="$1" reference="$2" order="$3" window="$4" name="$5" suffix="$6"
    local dir flags=(--order "$order" --window "$window") shown="--order $order --window $window"
    dir="$(trial ship-outliers "$seed")"
    if [ -n "$reference" ]; then
        flags+=(--reference "$reference")
        shown="--reference $reference $shown"
    fi
    local what="python3 bench/peer/robust.py <boresight simulate ship-outliers --seed $seed>/*.csv $shown"
    golden "$data/robust/$name.csv" "$what" robust.py "$dir"/*.csv "${flags[@]}"
    if [ "$suffix" = residuals ]; then
        golden "$data/robust/$name-residuals.csv" "$what --residuals" \
            robust.py "$dir"/*.csv "${flags[@]}" --residuals
    else
        { echo "# $what --residuals, excluded rows only"
          (cd "$peer" && python3 robust.py "$dir"/*.csv "${flags[@]}" --residuals) | awk 'NR == 1 || /,true$/'; } \
            > "$data/robust/$name-excluded.csv"
    fi
}
robust 1 eo 7 40 ship-outliers-seed1-L7-W40-eo residuals
robust 2 eo 7 40 ship-outliers-seed2-L7-W40-eo excluded
robust 3 "" 5 25 ship-outliers-seed3-L5-W25 excluded
robust 4 "" 7 40 ship-outliers-seed4-L7-W40 excluded

# Truth tracks: truth.py, plain Python, on the committed inputs.
truth="$data/truth"
golden "$truth/truth-tracks.golden.csv" \
    "python3 bench/peer/truth.py truth.csv ownship.csv attitude.csv sensors.csv" \
    truth.py "$truth/truth.csv" "$truth/ownship.csv" "$truth/attitude.csv" "$truth/sensors.csv"

echo "wrote the golden tables of $data; see git diff tests/data"
