#!/usr/bin/env bash
# Peak memory of `topopose run` over a long take against a short one: the
# same capture, its first 10 frames, then all N (default 1000), one process
# each, the same threads; memory must stay flat (the long run's peak within
# 10% of the short one's). The capture is a CMU take through synth (real
# motion, 8 ring cameras, grid 64), or random poses without ../shared/data.
# Usage: bench/pipeline/memory.sh [BUILD_DIR] [FRAMES]
set -euo pipefail
build=${1:-build}
frames=${2:-1000}
tool="$build/apps/topopose/topopose"
[ -x "$tool" ] || { echo "no $tool: build first (cmake --build $build)" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "needs GNU time (/usr/bin/time: apt-get install time)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bvh=../shared/data/bvh/cmu_131_03.bvh
if [ -f "$bvh" ]; then
  what="CMU 131_03 through synth, frame step 1"
  "$tool" synth --model human --bvh "$bvh" --max-frames "$frames" --cameras 8 --quiet --out "$work/cap"
else
  what="random poses"
  "$tool" synth --model human --poses "$frames" --cameras 8 --seed 3 --quiet --out "$work/cap"
fi
n=$(ls "$work/cap/truth" | wc -l)
peak() {  # peak resident memory (kB) of one run over frames 0..$1
  /usr/bin/time -f %M -o "$work/rss" "$tool" run --rig "$work/cap/rig.yaml" --model human --grid 64 \
    --threads 2 --quiet --frames "0:$1" --out "$work/out$1"
  cat "$work/rss"
}
short=$(peak 9)
long=$(peak $((n - 1)))
python3 - "$short" "$long" "$n" "$what" <<'PY'
import sys
short, long, n, what = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
print(f"{what}: peak memory 10 frames {short / 1024:.0f} MB, {n} frames {long / 1024:.0f} MB "
      f"(x{long / short:.2f}; flat means at most x1.10)")
PY
