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
median() { sort -n | awk '{a[NR]=$1} END {if (NR==0) print "none"; else print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
# run NAME DISPLAY PATH COMMAND...: the median frames/s while dragging along PATH.
run() {
  local name=$1 disp=$2 path=$3; shift 3
  Xvfb "$disp" -screen 0 1400x900x24 >/dev/null 2>&1 & local xpid=$!
  sleep 1.5
  mkdir -p "$work/xdg" "$work/home-$name"; chmod 700 "$work/xdg"
  DISPLAY=$disp XDG_RUNTIME_DIR=$work/xdg HOME=$work/home-$name "$@" >"$work/$name.out" 2>/dev/null & local apid=$!
  sleep 8
  local wid; wid=$(DISPLAY=$disp xdotool search --pid $apid 2>/dev/null | tail -1 || true)
  if [ -z "$wid" ]; then echo "no window for $name" >&2; kill $xpid; return 1; fi
  DISPLAY=$disp xdotool windowmove "$wid" 0 0 windowsize "$wid" 1400 900; sleep 1
  local y x0 x1 step
  case $path in
    slider) y=309; x0=1160; x1=1230; step=4 ;;
    orbit) y=450; x0=300; x1=700; step=8 ;;
  esac
  DISPLAY=$disp xdotool mousemove "$x0" "$y" mousedown 1; sleep 0.3
  local start; start=$(wc -l <"$work/$name.out")
  for _ in $(seq 6); do
    for x in $(seq "$x0" "$step" "$x1") $(seq "$x1" -"$step" "$x0"); do
      DISPLAY=$disp xdotool mousemove "$x" "$y"; sleep 0.02
    done
  done
  DISPLAY=$disp xdotool mouseup 1
  local lines; lines=$(tail -n +$((start + 2)) "$work/$name.out" | head -n -1 | awk '{print $1}')
  kill $apid $xpid 2>/dev/null; wait $apid $xpid 2>/dev/null || true
  echo "$lines" | median
}
args=(--stats)
[ -n "${OLD:-}" ] || args+=(--viewport-quality "${QUALITY:-adaptive}")
for path in slider orbit; do
  l=$(run "lightbench-$path" :71 "$path" "$bin" "${args[@]}")
  e=$(run "empty-$path" :72 "$path" "$empty")
  echo "$path drag: lightbench $l frames/s, empty window $e frames/s, ratio $(awk -v a="$l" -v b="$e" 'BEGIN {printf "%.2f", a / b}')"
done
