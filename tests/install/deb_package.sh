#!/usr/bin/env bash
# The Debian package of BUILD (`cpack -G DEB`), made in WORK: its name, its
# Depends (the tool's shared libraries, found by dpkg-shlibdeps, and the
# offscreen drawing), and its files (the tool: its front end, its full tool
# and its render plugin; the models, the libraries, headers and package files, nothing of the
# build or source tree).
# Usage: deb_package.sh BUILD SOURCE WORK
set -euo pipefail
build=$1 source=$2 work=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
(cd "$build" && cpack -G DEB -B "$work" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; fail "cpack"; }
deb=$(ls "$work"/topopose_*_*.deb 2>/dev/null | head -n 1)
[ -n "$deb" ] || fail "no topopose_<version>_<arch>.deb in $work"
echo "-- $(basename "$deb")"
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for d in libpcl-io1.13 libopencv-core libvtk9.1 libyaml-0-2 xvfb xauth libgl1-mesa-dri; do
  case "$depends" in *"$d"*) ;; *) fail "Depends lacks $d" ;; esac
done
[ "$(dpkg-deb -f "$deb" Package)" = topopose ] || fail "package name"
dpkg-deb -c "$deb" | awk '{print $NF}' >"$work/files"
for f in ./usr/bin/topopose ./usr/libexec/topopose/topopose-full ./usr/libexec/topopose/topopose-render.so \
         ./usr/share/topopose/models/human.json ./usr/share/topopose/models/hand.json \
         ./usr/share/topopose/models/quadruped.json ./usr/lib/cmake/topopose/topoposeConfig.cmake \
         ./usr/lib/cmake/topopose/topoposeConfigVersion.cmake ./usr/lib/pkgconfig/topopose.pc \
         ./usr/lib/libtopopose_pipeline.a ./usr/include/topopose/pipeline/frame_pipeline.h; do
  grep -qxF "$f" "$work/files" || fail "the package lacks $f"
done
if grep -E '/test_|/bench_|/fuzz_|CMakeFiles' "$work/files"; then fail "build files in the package"; fi
# No path of the machine that built it in the package's CMake files.
mkdir -p "$work/x" && dpkg-deb -x "$deb" "$work/x"
if grep -rlF -e "$source" -e "$build" "$work/x/usr/lib/cmake" "$work/x/usr/lib/pkgconfig"; then
  fail "the package's CMake or pkg-config files name the build machine's folders"
fi
echo "ok"
