#!/usr/bin/env bash
# Every benchmark in one command: bash scripts/bench.sh [ROWS]   (default 1000000)
# Simulates a large trial, times each analysis step (boresight bench), the GUI's frame
# time with that trial on screen (headless), and Boresight against the pandas/numpy/scipy
# peer end to end on the same files, side by side, with wall time and peak memory.
set -euo pipefail
rows="${1:-1000000}"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/boresight
"$bin" simulate large --rows "$rows" --out "$dir/trial" --seed 1 >/dev/null 2>&1
files=("$dir"/trial/*.csv)
echo "== $rows rows, $(du -sh "$dir/trial" | cut -f1) of CSV"
echo "== analysis steps (fastest of 3)"
"$bin" bench "${files[@]}"
echo "== GUI frame time (headless, 60 frames per view)"
cargo bench --quiet --bench gui_frames -- "$rows" 2>/dev/null | grep -v '^$'
echo "== end to end, side by side"
measure() { # label, command...
    local label="$1"
    shift
    if [ -x /usr/bin/time ]; then
        /usr/bin/time -f "$label,%e s wall,%M KB peak" "$@" >/dev/null 2>"$dir/time.txt" || { cat "$dir/time.txt"; exit 1; }
        tail -1 "$dir/time.txt"
    else
        local start=$SECONDS
        "$@" >/dev/null
        echo "$label,$((SECONDS - start)) s wall (install GNU time for peak memory)"
    fi
}
measure boresight "$bin" analyze "${files[@]}" --results "$dir/ours.csv"
measure peer python3 bench/peer/analyze_fast.py "${files[@]}"
python3 bench/peer/analyze_fast.py "${files[@]}" >"$dir/theirs.csv" 2>/dev/null
python3 bench/peer/compare_tables.py "$dir/ours.csv" "$dir/theirs.csv"
