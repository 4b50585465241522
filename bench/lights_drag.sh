#!/usr/bin/env bash
# Frames per second of the window while the Shininess slider is dragged back and forth, with the
# scene lit by 1 and by 8 lights: the cost of more lights where it is felt.
#
#   bench/lights_drag.sh [target/release/lightbench]
#
# Runs each case in a virtual X display (Xvfb) at 1400x900, drags with xdotool at about 50
# pointer events a second for 12 s, and prints the median of the window's `--stats` lines
# (frames per second, once a second). Needs xvfb and xdotool (apt-get install xvfb xdotool).
set -euo pipefail
bin=${1:-target/release/lightbench}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 - "$work" <<'PY'
import json, math, sys
work = sys.argv[1]
def scene(n):
    lights = [{"kind": "point", "position": [round(6 * math.cos(2 * math.pi * i / n), 2), 3,
               round(6 * math.sin(2 * math.pi * i / n) + 2, 2)],
               "ambient": "#0c0c0c", "diffuse": "#303030", "specular": "#303030"} for i in range(n)]
    json.dump({"lights": lights}, open(f"{work}/lights{n}.json", "w"))
scene(1); scene(8)
PY
median() { sort -n | awk '{a[NR]=$1} END {if (NR==0) print "none"; else print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
run() {
  local lights=$1 y=$2
  local disp=:$((90 + lights))
  Xvfb $disp -screen 0 1400x900x24 >/dev/null 2>&1 & local xpid=$!
  sleep 1.5
  export DISPLAY=$disp XDG_RUNTIME_DIR=$work/xdg
  mkdir -p "$XDG_RUNTIME_DIR"; chmod 700 "$XDG_RUNTIME_DIR"
  # COURSE=1: the course's scene, no file (for a version that reads no `lights`).
  local scene=(--scene "$work/lights$lights.json"); [ -z "${COURSE:-}" ] || scene=()
  HOME=$work/home$lights "$bin" --stats "${scene[@]}" >"$work/stats$lights" 2>/dev/null & local apid=$!
  sleep 8
  local wid; wid=$(xdotool search --pid $apid 2>/dev/null | tail -1 || true)
  if [ -z "$wid" ]; then echo "no window for $bin" >&2; kill $xpid; return 1; fi
  xdotool windowmove "$wid" 0 0 windowsize "$wid" 1400 900; sleep 1
  # The slider of "Shininess n" in the Material panel, right under the Lights panel.
  local x0=${X0:-1160} x1=${X1:-1240}
  xdotool mousemove "$x0" "$y" mousedown 1; sleep 0.3
  : >"$work/mark$lights"; local start; start=$(wc -l <"$work/stats$lights")
  for _ in $(seq 6); do
    for x in $(seq "$x0" 4 "$x1") $(seq "$x1" -4 "$x0"); do xdotool mousemove "$x" "$y"; sleep 0.02; done
  done
  xdotool mouseup 1
  local lines; lines=$(tail -n +$((start + 2)) "$work/stats$lights" | head -n -1 | awk '{print $1}')
  kill $apid $xpid 2>/dev/null; wait $apid $xpid 2>/dev/null || true
  echo "$lights light(s): median $(echo "$lines" | median) frames/s over $(echo "$lines" | wc -l) seconds ($(echo $lines))"
}
# ONLY=1 measures the 1-light case alone (another binary, another layout: X0, X1, Y1).
run 1 "${Y1:-309}"
[ -n "${ONLY:-}" ] || run 8 "${Y8:-470}"
