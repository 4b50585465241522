#!/usr/bin/env bash
# Frames per second of the window while the Shininess slider is dragged back and forth, with the
# scene lit by 1 and by 8 lights: the cost of more lights where it is felt.
#
#   bench/lights_drag.sh [target/release/lightbench]
#
# Runs each case in a virtual X display (Xvfb) at 1400x900, drags with xdotool at about 50
# pointer events a second for 12 s, and prints the median of the window's `--stats` lines
# (frames per second, once a second). SHADOWS=1: every light casts shadows (their maps are drawn
# once: the slider changes no map). Needs xvfb and xdotool (apt-get install xvfb xdotool).
set -euo pipefail
bin=${1:-target/release/lightbench}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 - "$work" "${SHADOWS:-}" <<'PY'
import json, math, sys
work, shadows = sys.argv[1], sys.argv[2] != ""
def scene(n):
    lights = [{"kind": "point", "position": [round(6 * math.cos(2 * math.pi * i / n), 2), 3,
               round(6 * math.sin(2 * math.pi * i / n) + 2, 2)],
               "ambient": "#0c0c0c", "diffuse": "#303030", "specular": "#303030",
               "shadows": shadows} for i in range(n)]
    json.dump({"lights": lights}, open(f"{work}/lights{n}.json", "w"))
scene(1); scene(8)
PY
. "$(dirname "$0")/lib.sh"
run() {
  local lights=$1 y=$2
  # COURSE=1: the course's scene, no file (for a version that reads no `lights`).
  local scene=(--scene "$work/lights$lights.json"); [ -z "${COURSE:-}" ] || scene=()
  # The slider of "Shininess n" in the Material panel, right under the Lights panel.
  local lines; lines=$(drag_rates "$work" "lights$lights" ":$((90 + lights))" "$y" "${X0:-1160}" "${X1:-1240}" 4 8 -- "$bin" --stats "${scene[@]}")
  echo "$lights light(s): median $(echo "$lines" | median) frames/s over $(echo "$lines" | wc -l) seconds ($(echo $lines))"
}
# ONLY=1 measures the 1-light case alone (another binary, another layout: X0, X1, Y1).
run 1 "${Y1:-355}"
[ -n "${ONLY:-}" ] || run 8 "${Y8:-516}"
