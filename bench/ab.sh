#!/usr/bin/env bash
# Side by side against another commit (issue 44): builds COMMIT in a worktree, then paints the
# same scene with both binaries in turn, A B A B ..., and prints per stage the median seconds of
# each (from --stats timings_s), the median ratio pair by pair, wall time, user and system CPU
# time (on a virtual machine first-touched memory shows as system time) and peak memory.
#   bench/ab.sh COMMIT [PAIRS] [-- RENDER ARGS...]
# Default scene: the README's poster (Rainier resampled to 1889 x 1880, 5284 x 3587); PAIRS 3.
# Timings are the machine's of the hour: quote the ratios, measured the same day.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: bench/ab.sh COMMIT [PAIRS] [-- RENDER ARGS...]" >&2; exit 2; }
commit=$1
shift
pairs=3
if [ $# -ge 1 ] && [ "$1" != "--" ]; then
  pairs=$1
  shift
fi
[ "${1:-}" = "--" ] && shift
work=${PANOMAP_AB_DIR:-/tmp/panomap-ab}
mkdir -p "$work"
old="$work/$(git rev-parse --short "$commit")"
if [ ! -x "$old/build/release/panomap" ]; then
  [ -d "$old" ] || git worktree add --detach "$old" "$commit" >/dev/null
  (cd "$old" && cmake --preset release >/dev/null && cmake --build --preset release --target panomap >/dev/null)
fi
new=build/release/panomap
[ -x "$new" ] || { echo "bench/ab.sh: build this checkout first (cmake --build --preset release)" >&2; exit 2; }
if [ $# -eq 0 ]; then
  dem="$work/rainier_1889x1880.tif"
  [ -f "$dem" ] || gdalwarp -q -ts 1889 1880 -r cubic data/mt_rainier_srtm3.tif "$dem"
  set -- "$dem" --size 5284x3587
fi
runs="$work/runs"
rm -rf "$runs" && mkdir -p "$runs"
for i in $(seq 1 "$pairs"); do
  for side in a b; do
    bin=$([ $side = a ] && echo "$new" || echo "$old/build/release/panomap")
    /usr/bin/time -f "%e %M %U %S" -o "$runs/$side$i.time" \
      "$bin" render "$@" --quiet --stats "$runs/$side$i.json" -o "$runs/$side$i.png"
  done
done
/usr/bin/python3 - "$runs" "$pairs" "$commit" <<'EOF'
import json, statistics, sys
runs, pairs, commit = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def load(side, i):
    j = json.load(open(f"{runs}/{side}{i}.json"))
    wall, rss, user, system = open(f"{runs}/{side}{i}.time").read().split()[-4:]
    t = {k: v for k, v in j["timings_s"].items() if isinstance(v, (int, float))}
    t["wall (process)"] = float(wall)
    t["user CPU (process)"] = float(user)
    t["system CPU (process)"] = float(system)
    t["peak memory (MB)"] = float(rss) / 1024
    return t
a = [load("a", i) for i in range(1, pairs + 1)]
b = [load("b", i) for i in range(1, pairs + 1)]
keys = [k for k in a[0] if all(k in r for r in a + b)]
print(f"| stage | this checkout (median s) | {commit} (median s) | ratio (median of pairs) |")
print("|---|---|---|---|")
for k in keys:
    ma = statistics.median(r[k] for r in a)
    mb = statistics.median(r[k] for r in b)
    ratios = [x[k] / y[k] for x, y in zip(a, b) if y[k] > 0]
    ratio = f"{statistics.median(ratios):.2f}" if ratios else "-"
    print(f"| {k} | {ma:.3f} | {mb:.3f} | {ratio} |")
EOF
