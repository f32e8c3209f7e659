#!/usr/bin/env bash
# scripts/render-snapshot.py without a display: a small run with snapshots by
# the built ldemctl, rendered under xvfb-run, and the PNG checked to show the
# field (not blank, not an outline, not one flat colour).
#   tests/deploy/headless_render_test.sh LDEMCTL SOURCE_DIR
# Exit 77 (ctest: skipped) without pvpython or xvfb-run.
set -euo pipefail
ldemctl=$1
source_dir=$2
for tool in pvpython xvfb-run; do
  if ! command -v "$tool" >/dev/null; then
    echo "skipped: no $tool (scripts/install-deps.sh installs python3-paraview and xvfb)"
    exit 77
  fi
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# tests/data/small_valid.textproto stores snapshots at 0.02 and 0.04 s; by
# 0.04 s the wave has crossed most of the lattice.
"$ldemctl" -q run "$source_dir/tests/data/small_valid.textproto" --out "$work/small.h5"
# Once in a CI run (ctest -j2) pvpython found no X server on the display
# xvfb-run had just started ("bad X server connection. DISPLAY=:99"): the
# server, not the script under test. So a failed render is tried once more on
# a fresh server, with Xvfb's own log shown, and a second failure fails.
render() {
  xvfb-run -a -e "$work/xvfb.log" -s "-screen 0 1280x800x24" \
    pvpython "$source_dir/scripts/render-snapshot.py" "$work/small.h5" --time 0.039 \
    -o "$work/small.png" > "$work/log" 2>&1
}
if ! render; then
  echo "render failed, once; Xvfb said:"; cat "$work/xvfb.log"; grep -v "^ *[0-9]* *0x" "$work/log"
  render || { cat "$work/xvfb.log" "$work/log"; echo "FAIL: the render failed twice"; exit 1; }
fi
cat "$work/log"
grep -q "at t = 0.0401" "$work/log" || { echo "FAIL: not the snapshot nearest 0.039 s"; exit 1; }

/usr/bin/python3 - "$work/small.png" <<'EOF'
import sys

import matplotlib.image
import numpy as np

image = matplotlib.image.imread(sys.argv[1])[:, :, :3]
assert image.shape[:2] == (800, 1280), f"size {image.shape[1]} x {image.shape[0]}"
# The middle of the picture, away from the colour bar and the axes.
h, w = image.shape[:2]
middle = image[h // 4:3 * h // 4, w // 4:3 * w // 4].reshape(-1, 3)
background = image[5, 5]
covered = np.mean(np.any(np.abs(middle - background) > 0.02, axis=1))
colours = len(np.unique(np.round(middle * 255).astype(np.uint8), axis=0))
print(f"middle: {covered:.0%} covered by the lattice, {colours} colours")
assert covered > 0.5, "the lattice does not fill the middle: blank, or an outline"
# One flat colour, shaded, gives about 50; the field about 1200.
assert colours > 200, "too few colours: the surface is not coloured by the field"
EOF
echo "PASS"
