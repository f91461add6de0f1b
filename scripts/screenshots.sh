#!/usr/bin/env bash
# Screenshots of the real window for the README, under Xvfb (no display needed):
#   bash scripts/screenshots.sh [OUT_DIR]     (default assets/)
# Needs Xvfb, xdotool and ImageMagick's import (Debian: xvfb xdotool imagemagick).
# The window opens on the demo trial with default settings (a fresh HOME), at the top
# left of a 1600x1000 screen with no window manager; tabs are clicked by position.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-assets}"
mkdir -p "$out"
cargo build --release --quiet
home="$(mktemp -d)"
display=":97"
Xvfb "$display" -screen 0 1600x1000x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
trap 'kill "$app" "$xvfb" 2>/dev/null; rm -rf "$home"' EXIT
sleep 2
DISPLAY="$display" HOME="$home" target/release/boresight >/dev/null 2>&1 &
app=$!
sleep 8
shot() { # name, then x y to click first (optional)
    local name="$1"
    shift
    if [ $# -ge 2 ]; then
        DISPLAY="$display" xdotool mousemove "$1" "$2" click 1
        sleep "${3:-3}"
    fi
    DISPLAY="$display" import -window root -crop 1500x920+0+0 +repage "$out/$name.png"
}
# Positions of the tabs and the "Verdicts first" buttons with the side panel as the
# demo trial lays it out (check the PNGs after a layout change).
shot results
shot results-calibrated 546 50
# Back to "Paper first" for the other views.
DISPLAY="$display" xdotool mousemove 478 50 click 1
sleep 1
shot tracks 461 18
shot residuals 530 18
shot histograms 615 18
shot ks 680 18
shot sweep 753 18 8
shot error-model 846 18 4
shot plan 933 18
echo "wrote $out/*.png"
