#!/usr/bin/env bash
# The finish and brushwork figures (tools/figures.cpp) at 1600x1000, default settings, over the
# bundled real DEMs. Usage: tools/figures.sh [BUILD_DIR] [extra render flags...]
# SIZE=5284x3587 tools/figures.sh gives the README's poster-size figures.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
shift || true
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
render() {  # name, then the DEM and its flags
  local name=$1
  shift
  mkdir -p "$out/$name"
  "$build/panomap" render "$@" --size "${SIZE:-1600x1000}" --quiet --layers "$out/$name" "${extra[@]}" -o "$out/$name/p.png"
  printf '%-10s %s\n' "$name" "$("$build/panomap_figures" "$out/$name")"
}
extra=("$@")
render rainier data/mt_rainier_srtm3.tif
render zion data/test/zion_srtm.tif --landcover data/test/zion_nlcd2011.tif
render st_helens /vsigzip/data/test/mt_st_helens_10m.dem.gz
render everest data/test/mt_everest_srtm3.tif
