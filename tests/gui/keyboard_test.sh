#!/bin/bash
# Keyboard smoke test under Xvfb with xdotool: space pauses, s steps once, space resumes, r
# resets, c writes a screenshot, k saves a checkpoint and o opens it (and refuses it once
# damaged, keeping the scene); propice-gui's --log-status lines show the step counter.
# KEYBOARD_TEST_SHOT=PNG: a picture of the screen with the damaged checkpoint's message.
# Usage: keyboard_test.sh GUI SCENE OUTDIR
set -u
gui=$1 scene=$2 out=$3
mkdir -p "$out"
log="$out/keyboard.log"
: > "$log"

display=""
for n in $(seq 91 140); do
  if [ ! -e "/tmp/.X11-unix/X$n" ] && [ ! -e "/tmp/.X$n-lock" ]; then display=":$n"; break; fi
done
[ -n "$display" ] || { echo "FAIL: no free X display"; exit 1; }
Xvfb "$display" -screen 0 1400x900x24 -nolisten tcp > "$out/xvfb.log" 2>&1 &
xvfb=$!
gui_pid=""
cleanup() {
  [ -n "$gui_pid" ] && kill "$gui_pid" 2> /dev/null
  kill "$xvfb" 2> /dev/null
  wait 2> /dev/null
}
trap cleanup EXIT
export DISPLAY=$display
for _ in $(seq 50); do xdotool getmouselocation > /dev/null 2>&1 && break; sleep 0.1; done

fail() {
  echo "FAIL: $*"
  echo "--- log"
  tail -n 30 "$log"
  exit 1
}
# The newest status line's worker step counter / state.
step() { grep '^status' "$log" | tail -n 1 | sed 's/.* step=\([0-9]*\).*/\1/'; }
state() { grep '^status' "$log" | tail -n 1 | sed 's/.*state=\([a-z]*\).*/\1/'; }
# Waits until the newest status line matches.
wait_for() {
  for _ in $(seq 100); do
    grep '^status' "$log" | tail -n 1 | grep -q "$1" && return 0
    sleep 0.1
  done
  return 1
}

"$gui" "$scene" --run --log-status --width 1024 --height 640 --out "$out" > "$log" 2>&1 &
gui_pid=$!
wait_for "state=running" || fail "the GUI did not start running"
window=""
for _ in $(seq 50); do
  window=$(xdotool search --name '^propice-gui' 2> /dev/null | head -n 1)
  [ -n "$window" ] && break
  sleep 0.1
done
[ -n "$window" ] || fail "no propice-gui window"
xdotool windowfocus --sync "$window" 2> /dev/null || true
press() { xdotool key --window "$window" "$1"; sleep 0.3; }

sleep 0.5
s0=$(step)
[ "${s0:-0}" -gt 0 ] || fail "no steps while running"

press space
wait_for "state=paused" || fail "space did not pause"
sleep 0.5
a=$(step)
sleep 1
b=$(step)
[ "$a" = "$b" ] || fail "paused, yet the step counter moved ($a -> $b)"
echo "paused at step $a"

press s
wait_for "step=$((a + 1)) " || fail "s did not advance one step (expected $((a + 1)), got $(step))"
press s
press s
wait_for "step=$((a + 3)) " || fail "three s did not give $((a + 3)) (got $(step))"
echo "stepped to $(step)"

# k saves a checkpoint of the paused run (to OUTDIR/checkpoint, the Output tab's default).
saved=$(step)
rm -f "$out/checkpoint"
press k
for _ in $(seq 50); do grep -q '^checkpoint saved ' "$log" && break; sleep 0.1; done
grep -q "^checkpoint saved $out/checkpoint step=$saved\$" "$log" ||
  fail "k saved no checkpoint at step $saved"
[ -s "$out/checkpoint" ] || fail "the checkpoint file is missing"
echo "checkpoint saved at step $saved"

press space
wait_for "state=running" || fail "space did not resume"
sleep 1
c=$(step)
[ "$c" -gt $((a + 3)) ] || fail "resumed, yet the step counter did not move ($c)"
echo "running again at step $c"

press r
wait_for "state=ready step=0 " || fail "r did not reset (state $(state), step $(step))"
echo "reset to step 0"

press c
for _ in $(seq 30); do grep -q '^screenshot ' "$log" && break; sleep 0.1; done
grep -q '^screenshot ' "$log" || fail "c wrote no screenshot"
shot=$(grep '^screenshot ' "$log" | tail -n 1 | cut -d' ' -f2-)
[ -s "$shot" ] || fail "screenshot $shot is missing"
# o opens it again in place of the reset scene: paused at the saved step.
press o
wait_for "state=paused step=$saved " || fail "o did not open the checkpoint at step $saved ($(step))"
grep -q "^checkpoint opened $out/checkpoint step=$saved\$" "$log" || fail "no checkpoint opened line"
echo "checkpoint opened at step $(step)"
press space
wait_for "state=running" || fail "the opened checkpoint does not run"
press space
wait_for "state=paused" || fail "space did not pause the opened checkpoint"
sleep 0.5
kept=$(step)
[ "$kept" -gt "$saved" ] || fail "the opened checkpoint did not step on ($kept)"
# A damaged checkpoint: the message, and the scene as it was.
printf 'X' | dd of="$out/checkpoint" bs=1 seek=100 conv=notrunc 2> /dev/null
press o
for _ in $(seq 30); do grep -q '^error .*checksum' "$log" && break; sleep 0.1; done
grep -q '^error .*checksum' "$log" || fail "a damaged checkpoint gave no error"
sleep 0.5
[ "$(step)" = "$kept" ] && [ "$(state)" = paused ] ||
  fail "a damaged checkpoint changed the scene (state $(state), step $(step), was $kept)"
echo "damaged checkpoint refused, the scene kept at step $kept"
[ -z "${KEYBOARD_TEST_SHOT:-}" ] || import -window root "$KEYBOARD_TEST_SHOT"
xdotool key --window "$window" Return
press h
kill -0 "$gui_pid" 2> /dev/null || fail "the GUI exited"
grep -q "^command pause" "$log" && grep -q "^command step" "$log" && grep -q "^command run" "$log" \
  && grep -q "^command reset" "$log" || fail "missing command lines"
echo PASS
