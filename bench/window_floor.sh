#!/usr/bin/env bash
# The window's floor, by renderer: the empty eframe window (examples/empty_window.rs) drawn by
# eframe's glow renderer (OpenGL: llvmpipe here) and by its wgpu one (Vulkan: lavapipe here),
# its slider dragged along the same path as bench/slider_drag.sh drags the workbench's, in one
# run, round after round; and glow's window with a picture made and uploaded each frame, as a
# viewport drawn by wgpu apart would be handed over: the size of the workbench's view at 35%
# (its moving frames) and whole (1051x850).
#
#   bench/window_floor.sh [ROUNDS]
#
# Prints each round's medians of frames/s while dragging and, last, the medians of the rounds.
# Builds bench/window_floor (its own workspace) into target/window-floor. Needs xvfb and
# xdotool (apt-get install xvfb xdotool).
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
export CARGO_TARGET_DIR=$PWD/target/window-floor
cargo build -q --release --manifest-path bench/window_floor/Cargo.toml
bin=$CARGO_TARGET_DIR/release/window-floor
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
. bench/lib.sh
variants=("glow" "wgpu" "glow 368x298" "glow 1051x850")
for round in $(seq "$rounds"); do
  for v in "${variants[@]}"; do
    name=${v// /-}
    # shellcheck disable=SC2086 # the variant is the renderer and, if any, the picture's size
    rate=$(drag_rates "$work" "$name-$round" :73 355 1160 1230 4 6 -- "$bin" $v | median)
    echo "$rate" >>"$work/$name"
    echo "round $round, $v: $rate frames/s"
  done
done
for v in "${variants[@]}"; do
  echo "empty window, slider dragged, $v: $(median <"$work/${v// /-}") frames/s"
done
