#!/usr/bin/env bash
# Issue 41's previews as the page gets them: `panomap serve` on the bundled Rainier, asked over
# HTTP by curl, one request at a time. After the first preview, eight further previews that
# change the light, then eight that change the tilt, then eight coarse frames of an orbit
# (480 x 270, depth=base); prints each run's median and mean of curl's total time (request,
# painting, PNG and transfer).
#   bench/serve-http.sh [PORT]   (about half a minute on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
P=build/release/panomap
PORT=${1:-18741}
LOG=$(mktemp)
"$P" serve data/mt_rainier_srtm3.tif --port "$PORT" >"$LOG" 2>&1 &
SERVER=$!
trap 'kill $SERVER 2>/dev/null || true; rm -f "$LOG"' EXIT
for _ in $(seq 1 120); do
  grep -q "http://" "$LOG" && break
  sleep 0.5
done
grep -q "http://" "$LOG" || { echo "bench/serve-http.sh: panomap serve did not start" >&2; cat "$LOG" >&2; exit 1; }
URL="http://127.0.0.1:$PORT"
get() {  # query: curl's total seconds
  curl -s -o /dev/null -w '%{time_total}\n' "$URL/preview.png?$1"
}
first=$(get "")
lights=$(for k in 0 1 2 3 4 5 6 7; do get "light.azimuth_deg=$((200 + 10 * k))"; done)
tilts=$(for k in 0 1 2 3 4 5 6 7; do get "camera.tilt_deg=$((26 + k))"; done)
coarse=$(for k in 1 2 3 4 5 6 7 8; do get "camera.heading_deg=$((260 + 2 * k))&depth=base&size=480x270"; done)
/usr/bin/python3 - "$first" "$lights" "$tilts" "$coarse" <<'PY'
import statistics, sys
first, *runs = sys.argv[1:]
print(f"first preview after load         {float(first):.3f} s")
for name, text in zip(["each further, another light", "each further, another tilt",
                       "each coarse frame (480x270)"], runs):
    t = [float(v) for v in text.split()]
    print("  ", " ".join(f"{v:.3f}" for v in t))
    print(f"{name:32} median {statistics.median(t):.3f} s, mean {statistics.mean(t):.3f} s ({len(t)})")
PY
