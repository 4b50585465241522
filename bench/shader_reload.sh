#!/usr/bin/env bash
# The shader lab, measured in the real window (release build, a virtual X display): the time
# from a save of scene.wgsl to the frame drawing it (--stats prints it), over 10 saves, and the
# CPU the window uses while idle with the folder watched (10 s, from /proc).
#
#   bench/shader_reload.sh [target/release/lightbench]
set -euo pipefail
bin=${1:-target/release/lightbench}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
mkdir -p "$work/lab" "$work/xdg" "$work/home"; chmod 700 "$work/xdg"
cp shaders/scene.wgsl shaders/composite.wgsl "$work/lab/"
disp=:93
Xvfb "$disp" -screen 0 1400x900x24 >/dev/null 2>&1 & xpid=$!
sleep 1.5
DISPLAY=$disp XDG_RUNTIME_DIR=$work/xdg HOME=$work/home "$bin" --shaders "$work/lab" --stats \
  >"$work/out" 2>/dev/null & apid=$!
sleep 8
# Idle: the window drew its first frames and nothing moves.
ticks() { awk '{print $14 + $15}' "/proc/$apid/stat"; }
t0=$(ticks); sleep 10; t1=$(ticks)
hz=$(getconf CLK_TCK)
echo "idle with the folder watched: $(awk -v a="$t0" -v b="$t1" -v hz="$hz" 'BEGIN {printf "%.1f", (b - a) / hz / 10 * 100}')% of one core"
for i in $(seq 10); do
  # A real edit each time: the ambient term scaled by a factor that changes.
  sed "s/working = t.ambient \* c + t.diffuse \* c + t.specular;/working = t.ambient * c * 1.0$i + t.diffuse * c + t.specular;/" \
    shaders/scene.wgsl >"$work/lab/scene.wgsl.new"
  mv "$work/lab/scene.wgsl.new" "$work/lab/scene.wgsl"
  sleep 1
done
kill $apid $xpid 2>/dev/null; wait $apid $xpid 2>/dev/null || true
grep "shader reloaded" "$work/out" | tail -n +2 | awk '{print $3}' >"$work/reloads"
echo "saves seen: $(wc -l <"$work/reloads") of 10"
echo "save to the frame drawing it: median $(sort -n "$work/reloads" | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}') ms, max $(sort -n "$work/reloads" | tail -1) ms"
