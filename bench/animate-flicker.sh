#!/usr/bin/env bash
# Issue 19's figures: flicker and frame time of coherent and image-space fly-throughs of the
# bundled Rainier at 1280 x 720, for a camera turning about its target at three speeds (about
# half a pixel, a pixel and a half and five pixels a frame), and for the gallery's fly-by.
#   bench/animate-flicker.sh [OUT_DIR]   (about 4 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
P=build/release/panomap
DEM=data/mt_rainier_srtm3.tif
T=${1:-$(mktemp -d)}
mkdir -p "$T"
turn() {  # name, fps, first heading: half a second to 270 degrees
  printf 'fps = %s\n[[keyframe]]\ntime_s = 0\ncamera.heading_deg = %s\n[[keyframe]]\ntime_s = 0.5\ncamera.heading_deg = 270\n' \
    "$2" "$3" >"$T/$1.toml"
}
turn drift_0.5px 12 269.95
turn drift_1.5px 12 269.85
turn turn_5px 24 269
cp docs/paths/rainier_flyby.toml "$T/flyby.toml"
for path in drift_0.5px drift_1.5px turn_5px flyby; do
  for mode in coherent image-space; do
    flag=$([ "$mode" = image-space ] && echo --image-space || true)
    "$P" animate "$DEM" --quiet --path "$T/$path.toml" $flag -o "$T/$path.$mode" \
      --video "$T/$path.$mode.mp4" --stats "$T/$path.$mode.json"
  done
done
/usr/bin/python3 - "$T" <<'PY'
import json, sys
t = sys.argv[1]
print(f"{'path':12} {'flicker coh':>11} {'img':>6} {'ratio':>6}  {'diff coh':>8} {'img':>6} {'ratio':>6}  {'s/frame':>7}")
for p in ["drift_0.5px", "drift_1.5px", "turn_5px", "flyby"]:
    c = json.load(open(f"{t}/{p}.coherent.json"))
    i = json.load(open(f"{t}/{p}.image-space.json"))
    d = lambda j: sum(f["difference"] for f in j["frames"][1:]) / (len(j["frames"]) - 1)
    fc, fi = c["flicker_mean"], i["flicker_mean"]
    print(f"{p:12} {fc:11.2f} {fi:6.2f} {fc / fi:6.2f}  {d(c):8.2f} {d(i):6.2f} {d(c) / d(i):6.2f}  "
          f"{c['seconds_per_frame']:7.2f}")
PY
