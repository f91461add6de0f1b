#!/usr/bin/env bash
# Every benchmark in one command: bash scripts/bench.sh [ROWS]   (default 1000000)
#
# For a simulated trial of ROWS measurements: each analysis step timed (boresight
# bench), the workbench's frame time in each view and its peak memory (headless), and
# Boresight against the vectorised pandas/numpy/scipy peer end to end on the same
# files, wall time and peak memory side by side, with their tables compared. The peer
# is PEER (default ../shared/bench/peer_fast.py, the one to beat; without it the
# repository's bench/peer/analyze_fast.py), run single-threaded in BLAS. When ROWS
# is not 1 000 000 the 1 M-row figures (end to end and the interactive steps) are
# measured too, in the same run. The last table puts every figure beside its target.
set -euo pipefail
rows="${1:-1000000}"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/boresight
peer="${PEER:-../shared/bench/peer_fast.py}"
if [ -f "$peer" ]; then
    peer_cmd=(env OPENBLAS_NUM_THREADS=1 python3 "$peer" analyze)
else
    echo "note: $peer not found; using bench/peer/analyze_fast.py" >&2
    peer_cmd=(python3 bench/peer/analyze_fast.py)
fi
summary="$dir/summary.csv"
echo "figure,Boresight,peer,target" >"$summary"

# label, command...: runs once, prints "label,SECONDS,KB" (GNU time) or "label,SECONDS,".
measure() {
    local label="$1"
    shift
    if [ -x /usr/bin/time ]; then
        /usr/bin/time -f "$label,%e,%M" -o "$dir/time.txt" "$@"
        cat "$dir/time.txt"
    else
        local start
        start=$(date +%s.%N)
        "$@"
        echo "$label,$(echo "$(date +%s.%N) - $start" | bc),"
    fi
}

# The step's seconds in a `boresight bench` table.
step() { grep "^$1" "$2" | head -1 | cut -d, -f2; }

# rows: simulates, benchmarks the steps and compares end to end; sets the globals
# ours_s, ours_kb, peer_s, peer_kb and steps (the bench table's file).
run_size() {
    local n="$1" trial="$dir/trial-$1"
    "$bin" simulate large --rows "$n" --out "$trial" --seed 1 >/dev/null 2>&1
    files=("$trial"/*.csv)
    echo
    echo "== $n rows, $(du -sh "$trial" | cut -f1) of CSV"
    echo "== analysis steps (boresight bench; fastest of the repeats)"
    local repeat=3
    [ "$n" -gt 4000000 ] && repeat=1
    steps="$dir/steps-$n.csv"
    "$bin" bench --repeat "$repeat" "${files[@]}" | tee "$steps"
    echo "== end to end, side by side (seconds, peak KB)"
    local ours theirs
    ours=$(measure boresight "$bin" analyze "${files[@]}" --results "$dir/ours-$n.csv" 2>/dev/null)
    if [ "${peer_cmd[-1]}" = analyze ]; then
        theirs=$(measure peer "${peer_cmd[@]}" "${files[@]}" --order 7 --window 40 --quiet --results "$dir/theirs-$n.csv" 2>/dev/null)
    else
        theirs=$(measure peer sh -c "$(printf '%q ' "${peer_cmd[@]}" "${files[@]}") >'$dir/theirs-$n.csv' 2>/dev/null")
    fi
    echo "$ours"
    echo "$theirs"
    local agreement
    # A disagreement is a result, not a reason to stop: it goes beside the figures.
    agreement=$(python3 bench/peer/compare_tables.py "$dir/ours-$n.csv" "$dir/theirs-$n.csv" 2>&1) || true
    echo "$agreement"
    echo "$n rows: the results table beside the peer's,${agreement//,/;},,the same table (1e-9 relative + 1e-9 absolute)" >>"$summary"
    ours_s=$(echo "$ours" | cut -d, -f2)
    ours_kb=$(echo "$ours" | cut -d, -f3)
    peer_s=$(echo "$theirs" | cut -d, -f2)
    peer_kb=$(echo "$theirs" | cut -d, -f3)
}

mb() { [ -n "$1" ] && echo "$(($1 / 1024)) MB" || echo "?"; }
ratio() { python3 -c "print(f'{float($1) / float($2):.1f}x')"; }

run_size "$rows"
echo "$rows rows: analyze wall,$ours_s s,$peer_s s,<= 2 s and >= 5x the peer at 16 M ($(ratio "$peer_s" "$ours_s") now)" >>"$summary"
echo "$rows rows: analyze peak memory,$(mb "$ours_kb"),$(mb "$peer_kb"),<= 1.2 GB at 16 M" >>"$summary"
cli_kb="$ours_kb"

# rows: the workbench headless on the trial run_size made for rows (its views, load,
# Exclude outliers and report export), beside the CLI's peak memory cli_kb.
run_gui() {
    local n="$1" cli_kb="$2" gui="$dir/gui-$1.csv"
    echo
    echo "== workbench with the $n-row trial (headless; 60 frames per view)"
    cargo bench --quiet --bench gui_frames -- "$dir/trial-$n" 2>/dev/null | grep -v '^$' | tee "$gui"
    while IFS=, read -r view _ _ _ fps; do
        echo "$n rows: workbench $view,$fps fps,,>= 30 fps" >>"$summary"
    done < <(grep -v '^view,\|^workbench' "$gui")
    local gui_mb load_s cli_s outliers_s slowest
    gui_mb=$(grep "^workbench peak memory" "$gui" | cut -d, -f2 | cut -d' ' -f1)
    if [ -n "$gui_mb" ] && [ -n "$cli_kb" ]; then
        echo "$n rows: workbench peak memory,$gui_mb MB ($(ratio "$gui_mb" "$((cli_kb / 1024))") the CLI's),,<= 1.5x the CLI's" >>"$summary"
    fi
    load_s=$(grep "^workbench load to results" "$gui" | cut -d, -f2)
    cli_s=$(grep "^workbench CLI analyze" "$gui" | cut -d, -f2)
    outliers_s=$(grep "^workbench exclude outliers" "$gui" | cut -d, -f2)
    # Every frame timed: the views' slowest and those during the load, the click and
    # the export.
    slowest=$(awk -F, '/^view,|^workbench (CLI|peak|session)/ {next} {v = /^workbench/ ? $3 : $4} v + 0 > m {m = v + 0} END {print m}' "$gui")
    session_slowest=$(awk -F, '/^workbench session/ && $3 + 0 > m {m = $3 + 0} END {print m}' "$gui")
    echo "$n rows: workbench load to results on screen,$load_s s ($(ratio "$load_s" "$cli_s") the CLI's $cli_s s),,<= 1.3x the CLI's at 1 M" >>"$summary"
    echo "$n rows: workbench Exclude outliers to results on screen,$outliers_s s,,<= 0.5 s at 1 M" >>"$summary"
    echo "$n rows: workbench slowest frame (views; load; the click; report export),$slowest ms,,<= 50 ms at 1 M" >>"$summary"
    echo "$n rows: workbench slowest frame while a session is saved and opened,$session_slowest ms,,<= 100 ms" >>"$summary"
}

run_gui "$rows" "$cli_kb"

if [ "$rows" != 1000000 ]; then
    run_size 1000000
    run_gui 1000000 "$ours_kb"
fi
steps1="$dir/steps-1000000.csv"
echo "1 M rows: analyze wall,$ours_s s,$peer_s s,>= 20x the peer ($(ratio "$peer_s" "$ours_s") now)" >>"$summary"
echo "1 M rows: order change (full re-analysis),$(step "change order" "$steps1") s,,<= 0.1 s" >>"$summary"
echo "1 M rows: error model of every sensor,$(step "error model" "$steps1") s,,<= 0.2 s" >>"$summary"
echo "1 M rows: order sweep 3/5/7/9,$(step "order sweep" "$steps1") s,,<= 0.5 s" >>"$summary"

echo
echo "== every figure beside its target"
column -s, -t <"$summary"
