#!/usr/bin/env bash
# Reading a large mesh, and orbiting it: a generated sphere of 1,000,000 triangles as an OBJ.
#
#   bench/mesh_orbit.sh [target/release/lightbench] [TRIANGLES]
#
# Prints the time `lightbench render` spends on the scene (reading, normals, upload) and its
# peak memory (GNU time), then opens the window on it in a virtual X display (Xvfb) at
# 1400x900, orbits by dragging in the view with xdotool (about 50 pointer events a second for
# 12 s) and prints the median of the window's `--stats` frames per second; the course's scene,
# orbited the same way, for comparison. Needs xvfb, xdotool and /usr/bin/time.
set -euo pipefail
bin=${1:-target/release/lightbench}
triangles=${2:-1000000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cargo run -q --release --example big_obj -- "$triangles" "$work/big.obj"
echo '{"objects": [{"kind": "mesh", "path": "big.obj", "material": {"preset": "chrome"}}]}' >"$work/big.json"
echo '{}' >"$work/course.json"
echo "$(du -m "$work/big.obj" | cut -f1) MiB OBJ of $triangles triangles:"
/usr/bin/time -f "peak memory %M KiB" "$bin" render --scene "$work/big.json" --size 1400x900 --stats --out "$work/big.png" 2>&1 |
  grep -E "^(scene|total)|peak memory"

median() { sort -n | awk '{a[NR]=$1} END {if (NR==0) print "none"; else print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
orbit() {
  local name=$1 n=$2
  local disp=:$((80 + n))
  Xvfb $disp -screen 0 1400x900x24 >/dev/null 2>&1 & local xpid=$!
  sleep 1.5
  export DISPLAY=$disp XDG_RUNTIME_DIR=$work/xdg
  mkdir -p "$XDG_RUNTIME_DIR"; chmod 700 "$XDG_RUNTIME_DIR"
  HOME=$work/home$n "$bin" --stats --scene "$work/$name.json" >"$work/stats$n" 2>/dev/null & local apid=$!
  # Time to open the window and read the mesh (in the background, the window drawing).
  sleep 12
  local wid; wid=$(xdotool search --pid $apid 2>/dev/null | tail -1 || true)
  if [ -z "$wid" ]; then echo "no window for $bin" >&2; kill $xpid; return 1; fi
  xdotool windowmove "$wid" 0 0 windowsize "$wid" 1400 900; sleep 1
  local y=450 x0=300 x1=700
  xdotool mousemove "$x0" "$y" mousedown 1; sleep 0.3
  local start; start=$(wc -l <"$work/stats$n")
  for _ in $(seq 6); do
    for x in $(seq "$x0" 8 "$x1") $(seq "$x1" -8 "$x0"); do xdotool mousemove "$x" "$y"; sleep 0.02; done
  done
  xdotool mouseup 1
  local lines; lines=$(tail -n +$((start + 2)) "$work/stats$n" | head -n -1 | awk '{print $1}')
  kill $apid $xpid 2>/dev/null; wait $apid $xpid 2>/dev/null || true
  echo "orbiting $name: median $(echo "$lines" | median) frames/s over $(echo "$lines" | wc -l) seconds ($(echo $lines))"
}
orbit big 1
orbit course 2
