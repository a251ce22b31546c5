#!/bin/sh
# A bad scene: propice-gui shows the batch tool's message (here also on stderr) in a dialog and
# keeps running; it exits 0 after its frames and the screenshot still shows the UI.
# Usage: bad_scene_test.sh GUI CHECKER SCENE OUTDIR
set -eu
gui=$1 checker=$2 scene=$3 out=$4
mkdir -p "$out"
xvfb-run -a -s "-screen 0 1400x900x24" \
  "$gui" "$scene" --width 1024 --height 640 --quit-after-frames 10 \
  --screenshot "$out/bad_scene.png" 2> "$out/bad_scene.err"
cat "$out/bad_scene.err"
grep -q "ice.dx" "$out/bad_scene.err"
test -s "$out/bad_scene.png"
