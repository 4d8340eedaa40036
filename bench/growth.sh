#!/usr/bin/env bash
# Growth (issue "Poster size in seconds"): each per-pixel stage against linear in output
# pixels (2642x1794 vs 5284x3587, median of 3 runs each), and the cost of 4x the DEM cells at
# a fixed output size.
set -euo pipefail
cd "$(dirname "$0")/.."
P=build/release/panomap
T=$(mktemp -d)
DEM=data/mt_rainier_srtm3.tif
gdalwarp -q -overwrite -ts 2402 2402 -r cubic "$DEM" "$T/dem4x.tif"
for k in 1 2 3; do
  $P render "$DEM" --size 2642x1794 --quiet --stats "$T/half$k.json" -o "$T/half.png"
  $P render "$DEM" --size 5284x3587 --quiet --stats "$T/full$k.json" -o "$T/full.png"
  $P render "$T/dem4x.tif" --size 5284x3587 --quiet --stats "$T/dem4x$k.json" -o "$T/dem4x.png"
done
/usr/bin/python3 - "$T" <<'PY'
import json, statistics, sys
t = sys.argv[1]
def med(name, stage):
    return statistics.median(json.load(open(f"{t}/{name}{k}.json"))["timings_s"][stage] for k in (1, 2, 3))
print("stage        2642x1794  5284x3587  ratio/4")
for s in ["gbuffer", "smoothing", "base", "fall_lines", "trees", "strokes", "water", "compose", "write"]:
    a, b = med("half", s), med("full", s)
    print(f"{s:<12} {a:9.2f}  {b:9.2f}  {b / a / 4:7.2f}")
a, b = med("full", "total"), med("dem4x", "total")
print(f"4x DEM cells at 5284x3587: {a:.2f} s -> {b:.2f} s ({b / a:.2f}x)")
PY
rm -rf "$T"
