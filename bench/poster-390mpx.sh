#!/usr/bin/env bash
# Issue 18's print-size figure: a 2 m x 1.4 m poster at 300 dpi (23622 x 16536, 390 Mpx) of
# the bundled Rainier, painted in tiles, against the untiled 5284 x 3587 poster on the same
# machine the same day: wall time, peak memory, and time per pixel.
#   bench/poster-390mpx.sh [OUT_DIR]   (about 8 minutes on 2 cores; needs 2 GB of disk)
set -euo pipefail
cd "$(dirname "$0")/.."
P=build/release/panomap
DEM=data/mt_rainier_srtm3.tif
T=${1:-$(mktemp -d)}
mkdir -p "$T"
run() {  # name, args...: wall s and peak MB from /usr/bin/time
  local name=$1
  shift
  /usr/bin/time -f "%e %M" -o "$T/$name.time" "$P" render "$DEM" --quiet "$@"
}
run untiled --size 5284x3587 --stats "$T/untiled.json" -o "$T/untiled.png"
run big --size 23622x16536 --stats "$T/big.json" -o "$T/big.tif"
/usr/bin/python3 - "$T" <<'PY'
import json, sys
t = sys.argv[1]
def figures(name, w, h):
    wall, kb = open(f"{t}/{name}.time").read().split()
    return float(wall), float(kb) / 1024, float(wall) / (w * h) * 1e6
u = figures("untiled", 5284, 3587)
b = figures("big", 23622, 16536)
tiles = json.load(open(f"{t}/big.json"))
print(f"untiled 5284x3587:   {u[0]:7.1f} s, peak {u[1]:6.0f} MB, {u[2]:.3f} us/px")
print(f"tiled 23622x16536:   {b[0]:7.1f} s, peak {b[1]:6.0f} MB, {b[2]:.3f} us/px "
      f"({len(tiles['tiles'])} tiles of {tiles['tile_size']}, halo {tiles['tile_halo']})")
print(f"per-pixel time ratio: {b[2] / u[2]:.2f} (target <= 1.3); peak target <= 4096 MB")
print("stage seconds (tiled):", {k: round(v, 1) for k, v in tiles["timings_s"].items()})
PY
