#!/usr/bin/env bash
# Per-frame time of every stage of `topopose run` on synthetic captures
# (8 cameras, 640x480), one frame at a time (--threads 1), at several grid
# sizes: the medians and maxima of OUT/summary.json, as a table.
# Usage: bench/pipeline/per_frame.sh [BUILD_DIR] [POSES]
set -euo pipefail
build=${1:-build}
poses=${2:-20}
tool="$build/apps/topopose/topopose"
[ -x "$tool" ] || { echo "no $tool: build first (cmake --build $build)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-6s %-5s %8s %8s %8s %8s %8s %8s  %s\n' model grid hull thin graph match total fps matched
for model in human hand; do
  "$tool" synth --model "$model" --poses "$poses" --cameras 8 --seed 11 --quiet --out "$work/$model" 
  for grid in 40 64 100 128; do
    out="$work/$model-$grid"
    "$tool" run --rig "$work/$model/rig.yaml" --model "$model" --grid "$grid" --threads 1 --quiet \
      --out "$out"
    python3 - "$out/summary.json" "$model" "$grid" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
t = s["timings_ms"]
med = lambda k: t.get(k, {}).get("median", float("nan"))
print(f"{sys.argv[2]:<6} {sys.argv[3]:<5} {med('hull'):8.1f} {med('thinning'):8.1f} {med('graph'):8.1f} "
      f"{med('matching'):8.2f} {med('total'):8.1f} {1000.0 / med('total'):8.1f}  "
      f"{s['by_status']['matched']}/{s['frames']}")
PY
  done
done
echo "(milliseconds per frame, medians over $poses frames; hull includes reading the PNGs and post-processing)"
