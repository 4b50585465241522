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

. "$(dirname "$0")/lib.sh"
orbit() {
  local name=$1 n=$2
  # 12 s to open the window and read the mesh (in the background, the window drawing).
  local lines; lines=$(drag_rates "$work" "$name" ":$((80 + n))" 450 300 700 8 12 -- "$bin" --stats --scene "$work/$name.json")
  echo "orbiting $name: median $(echo "$lines" | median) frames/s over $(echo "$lines" | wc -l) seconds ($(echo $lines))"
}
orbit big 1
orbit course 2
