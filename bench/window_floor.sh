#!/usr/bin/env bash
# The window's floor, by renderer: the empty eframe window (examples/empty_window.rs) drawn by
# eframe's glow renderer (OpenGL: llvmpipe here) and by its wgpu one (Vulkan: lavapipe here),
# its slider dragged along the same path as bench/slider_drag.sh drags the workbench's, in one
# run, round after round:
#
#   bench/window_floor.sh [ROUNDS]
#
# Prints each round's medians of frames/s while dragging and, last, the medians of the rounds
# and their ratio. Builds bench/window_floor (its own workspace) into target/window-floor.
# Needs xvfb and xdotool (apt-get install xvfb xdotool).
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
export CARGO_TARGET_DIR=$PWD/target/window-floor
cargo build -q --release --manifest-path bench/window_floor/Cargo.toml
bin=$CARGO_TARGET_DIR/release/window-floor
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
. bench/lib.sh
: >"$work/glow"; : >"$work/wgpu"
for round in $(seq "$rounds"); do
  for renderer in glow wgpu; do
    rate=$(drag_rates "$work" "$renderer-$round" :73 355 1160 1230 4 6 -- "$bin" "$renderer" | median)
    echo "$rate" >>"$work/$renderer"
    echo "round $round, $renderer: $rate frames/s"
  done
done
g=$(median <"$work/glow"); w=$(median <"$work/wgpu")
echo "empty window, slider dragged: glow $g frames/s, wgpu $w frames/s, glow / wgpu $(awk -v a="$g" -v b="$w" 'BEGIN {printf "%.2f", a / b}')"
