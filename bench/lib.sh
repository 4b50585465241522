# What the bench scripts share (sourced): a window in a virtual X display, dragged with
# xdotool at about 50 pointer events a second, and the median of what it printed.

median() { sort -n | awk '{a[NR]=$1} END {if (NR==0) print "none"; else print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }

# drag_rates WORK NAME DISPLAY Y X0 X1 STEP SETTLE -- COMMAND...: runs COMMAND (it prints a
# frames/s line a second) in a 1400x900 display, waits SETTLE seconds for it to start, drags
# along y = Y from X0 to X1 and back 6 times (STEP pixels a move), and prints the first field
# of each whole second's line while dragging.
drag_rates() {
  local work=$1 name=$2 disp=$3 y=$4 x0=$5 x1=$6 step=$7 settle=$8; shift 9
  Xvfb "$disp" -screen 0 1400x900x24 >/dev/null 2>&1 & local xpid=$!
  sleep 1.5
  mkdir -p "$work/xdg" "$work/home-$name"; chmod 700 "$work/xdg"
  DISPLAY=$disp XDG_RUNTIME_DIR=$work/xdg HOME=$work/home-$name "$@" >"$work/$name.out" 2>/dev/null & local apid=$!
  sleep "$settle"
  local wid; wid=$(DISPLAY=$disp xdotool search --pid $apid 2>/dev/null | tail -1 || true)
  if [ -z "$wid" ]; then echo "no window for $name" >&2; kill $xpid; return 1; fi
  DISPLAY=$disp xdotool windowmove "$wid" 0 0 windowsize "$wid" 1400 900; sleep 1
  DISPLAY=$disp xdotool mousemove "$x0" "$y" mousedown 1; sleep 0.3
  local start; start=$(wc -l <"$work/$name.out")
  for _ in $(seq 6); do
    for x in $(seq "$x0" "$step" "$x1") $(seq "$x1" -"$step" "$x0"); do
      DISPLAY=$disp xdotool mousemove "$x" "$y"; sleep 0.02
    done
  done
  DISPLAY=$disp xdotool mouseup 1
  # Whole seconds of dragging only: not the line it began in, nor the one it ended in.
  tail -n +$((start + 2)) "$work/$name.out" | head -n -1 | grep "frames/s" | awk '{print $1}'
  kill $apid $xpid 2>/dev/null; wait $apid $xpid 2>/dev/null || true
}
