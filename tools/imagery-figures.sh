#!/usr/bin/env bash
# The figures of issue 45 (the colours of the place): Zion with its NLCD at 1600x1000, painted
# without and with a Landsat 8 image of the same ground, and per class the painting's CIELAB
# mean (hue, chroma) against the image's where the picture shows the class (--stats
# palettes.*.image_in_view) and over the whole tile (palettes.*.image); the interior rock
# texture with and without; the tones' thirds; and the shaded snow's b* on every bundled DEM.
#   tools/imagery-figures.sh [BUILD_DIR] [IMAGE]
# IMAGE defaults to ../shared/data/zion_landsat8_rgb.tif (30 m), else the bundled 90 m copy.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
image=${2:-../shared/data/zion_landsat8_rgb.tif}
[ -f "$image" ] || image=data/test/zion_landsat8_rgb_90m.tif
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
zion=(data/test/zion_srtm.tif --landcover data/test/zion_nlcd2011.tif --size "${SIZE:-1600x1000}")
for side in plain imagery; do
  mkdir -p "$out/$side"
  extra=()
  [ $side = imagery ] && extra=(--imagery "$image")
  "$build/panomap" render "${zion[@]}" "${extra[@]}" --quiet --layers "$out/$side" \
    --stats "$out/$side/s.json" -o "$out/$side/p.png"
  "$build/panomap_figures" "$out/$side" >"$out/$side/f.json"
done
/usr/bin/python3 - "$out" <<'EOF'
import json, sys
out = sys.argv[1]
f = {s: json.load(open(f"{out}/{s}/f.json")) for s in ("plain", "imagery")}
st = json.load(open(f"{out}/imagery/s.json"))
pal = st["palettes"]["classes"]
print("class      painting (no imagery)   painting (imagery)   image in view   whole image   "
      "hue gap  chroma ratio")
for k in ("rock", "shrub", "evergreen", "grass"):
    if f"colour_{k}" not in f["imagery"] or "image_in_view" not in pal[k]:
        continue
    a, b = f["plain"][f"colour_{k}"], f["imagery"][f"colour_{k}"]
    v, w = pal[k]["image_in_view"], pal[k]["image"]
    gap = abs(b[0] - v["hue_deg"]) % 360
    gap = min(gap, 360 - gap)
    print(f"{k:10s} {a[0]:5.1f} deg, C {a[1]:5.2f}      {b[0]:5.1f} deg, C {b[1]:5.2f}    "
          f"{v['hue_deg']:5.1f}, {v['chroma']:5.2f}    {w['hue_deg']:5.1f}, {w['chroma']:5.2f}   "
          f"{gap:5.1f}    {b[1] / v['chroma']:.2f}")
r0, r1 = f["plain"].get("texture_interior_rock", 0), f["imagery"].get("texture_interior_rock", 0)
print(f"interior rock texture: {r0:.2f} without, {r1:.2f} with ({r1 / r0:.2f}x)")
worst = 0
for k, sets in st["tones"].items():
    for s in sets.values():
        if s["count"] >= 1000:
            worst = max(worst, max(abs(x - 1 / 3) for x in s["fractions"]))
print(f"tones: largest departure from a third {100 * worst:.2f} %")
print(f"imagery: {st['palettes']['imagery']}")
EOF
for dem in data/mt_rainier_srtm3.tif /vsigzip/data/test/mt_st_helens_10m.dem.gz data/test/mt_everest_srtm3.tif; do
  rm -rf "$out/snow" && mkdir -p "$out/snow"
  "$build/panomap" render "$dem" --size "${SIZE:-1600x1000}" --quiet --layers "$out/snow" -o "$out/snow/p.png"
  printf '%-46s %s\n' "$dem" "$("$build/panomap_figures" "$out/snow" | /usr/bin/python3 -c \
    'import json,sys; d=json.load(sys.stdin); print("snow in shade b*", d.get("snow_shade_b", "no shaded snow"))')"
done
