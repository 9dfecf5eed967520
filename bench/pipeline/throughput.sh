#!/usr/bin/env bash
# Frames per second of the whole `topopose run` (depth hull, thinning, tree,
# matching, the results written; no sequence pass) on one synthetic depth
# camera of the hand at grid 100, the sensor model of bench/accuracy's
# hand_*_d1 sets: spread, flexed and tilted hands. Each take runs with 1 and
# with 2 threads (frames in parallel), then once more with every frame already
# done, which costs the start-up alone (loading the tool, its look-up tables,
# the model and the rig). fps = frames / wall time; "steady" leaves the
# start-up out, what a long take sees.
# Usage: bench/pipeline/throughput.sh [BUILD_DIR] [POSES]
set -euo pipefail
build=${1:-build}
poses=${2:-100}
tool="$build/apps/topopose/topopose"
[ -x "$tool" ] || { echo "no $tool: build first (cmake --build $build)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sensor="--depth-cameras 1 --depth-noise 0.0015 --depth-step 0.0028 --drop-edges --holes 0.01"
now() { python3 -c 'import time; print(time.monotonic())'; }
printf '%-8s %7s %8s %9s %8s %8s %9s  %s\n' take frames threads "wall s" start fps steady "matched/partial/aborted"
for take in spread flexed tilted; do
  case $take in
    spread) pose="" ;;
    flexed) pose="--flexion 0.3:0.9" ;;
    tilted) pose="--tilt 90 --flexion 0.05:0.6" ;;
  esac
  # shellcheck disable=SC2086
  "$tool" synth --model hand --poses "$poses" --seed 7 $pose $sensor --quiet --out "$work/$take"
  for threads in 1 2; do
    out="$work/$take-$threads"
    t0=$(now)
    "$tool" run --depth-rig "$work/$take/depth_rig.yaml" --model hand --grid 100 --no-track \
      --threads "$threads" --quiet --out "$out"
    t1=$(now)
    "$tool" run --depth-rig "$work/$take/depth_rig.yaml" --model hand --grid 100 --no-track \
      --threads "$threads" --quiet --out "$out"
    t2=$(now)
    python3 - "$out/summary.json" "$take" "$threads" "$t0" "$t1" "$t2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
take, threads = sys.argv[2], sys.argv[3]
t0, t1, t2 = map(float, sys.argv[4:7])
n = s["frames"]
wall, start = t1 - t0, t2 - t1
b = s["by_status"]
print(f"{take:<8} {n:7d} {threads:>8} {wall:9.2f} {start:8.2f} {n / wall:9.1f} {n / max(wall - start, 1e-9):9.1f}"
      f"  {b.get('matched', 0)}/{b.get('partial', 0)}/{b.get('aborted', 0)}")
PY
  done
done
echo "(grid 100, one depth camera 640x480; start: a second run with every frame done; steady = frames / (wall - start))"
