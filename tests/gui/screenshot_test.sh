#!/bin/sh
# propice-gui opens a scene under Xvfb, draws N frames, writes a screenshot and exits 0; the
# checker then looks at the PNG (size, not blank, panel and 3D view differ).
# Usage: screenshot_test.sh GUI CHECKER SCENE OUTDIR
set -eu
gui=$1 checker=$2 scene=$3 out=$4
mkdir -p "$out"
rm -f "$out/screenshot.png"
xvfb-run -a -s "-screen 0 1400x900x24" \
  "$gui" "$scene" --width 1280 --height 720 --quit-after-frames 20 --out "$out" \
  --screenshot "$out/screenshot.png"
"$checker" "$out/screenshot.png" 1280 720
