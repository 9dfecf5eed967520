#!/usr/bin/env bash
# Side-by-side thinning benchmark: topopose's ACK3a against scikit-image's
# skeletonize_3d (Lee 1994) on the same volumes in one run: a ball, a torus,
# a star and synthetic human hulls at grid 64, 100, 128 and 256. Prints our own
# timing table, then: shape, voxels, our ms, skimage ms, ends/junctions of
# both (and skeleton sizes).
#
# Usage: bench/thinning/compare_skimage.sh [BUILD_DIR] [REPEAT]
#   BUILD_DIR: a build folder holding bench/thinning/bench_thinning
#   (default: build). scikit-image is installed from Debian
#   (python3-skimage) when missing: it is a dependency of this benchmark
#   only, never of the tool.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-build}"
repeat="${2:-5}"
exe="$build/bench/thinning/bench_thinning"
# Debian's interpreter: python3-skimage installs there (a pyenv or venv
# python3 first on PATH would not see it). PYTHON overrides.
py="${PYTHON:-/usr/bin/python3}"
if [ ! -x "$exe" ]; then
  echo "compare_skimage: $exe not found: build the bench_thinning target first" >&2
  exit 1
fi
if ! "$py" -c "import skimage, scipy" 2>/dev/null; then
  SUDO=
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
  echo "compare_skimage: installing python3-skimage (Debian) for this benchmark" >&2
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get install -y -qq --no-install-recommends python3-skimage python3-scipy >/dev/null
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$exe" --write "$work" --repeat "$repeat"
echo
echo "side by side on one core (ours: distance selection, 1 thread; both: median of $repeat runs):"
"$py" "$here/skimage_side.py" "$work" "$repeat"
