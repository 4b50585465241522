#!/usr/bin/env bash
# Frames per second while dragging, the workbench against an empty eframe window of the same
# size (examples/empty_window.rs: one slider where the workbench has its Shininess n), along
# the same pointer paths, in one run:
#
#   bench/slider_drag.sh [target/release/lightbench]
#
# Each window runs in a virtual X display (Xvfb) at 1400x900; xdotool drags at about 50
# pointer events a second for 12 s, first the Shininess n slider back and forth, then an orbit
# (left drag across the view); the medians of the windows' `--stats`/frames-per-second lines
# are printed, and their ratio. QUALITY=always-full measures the workbench with adaptive
# quality off (--viewport-quality); OLD=1 runs a binary without that option. Needs xvfb and
# xdotool (apt-get install xvfb xdotool).
set -euo pipefail
bin=${1:-target/release/lightbench}
cargo build -q --release --example empty_window
empty=target/release/examples/empty_window
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
. "$(dirname "$0")/lib.sh"
# run NAME DISPLAY PATH COMMAND...: the median frames/s while dragging along PATH.
run() {
  local name=$1 disp=$2 path=$3; shift 3
  case $path in
    slider) drag_rates "$work" "$name" "$disp" 355 1160 1230 4 8 -- "$@" | median ;;
    orbit) drag_rates "$work" "$name" "$disp" 450 300 700 8 8 -- "$@" | median ;;
  esac
}
args=(--stats)
[ -n "${OLD:-}" ] || args+=(--viewport-quality "${QUALITY:-adaptive}")
for path in slider orbit; do
  l=$(run "lightbench-$path" :71 "$path" "$bin" "${args[@]}")
  e=$(run "empty-$path" :72 "$path" "$empty")
  echo "$path drag: lightbench $l frames/s, empty window $e frames/s, ratio $(awk -v a="$l" -v b="$e" 'BEGIN {printf "%.2f", a / b}')"
done
