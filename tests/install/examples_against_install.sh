#!/usr/bin/env bash
# Stages the install of BUILD in WORK/stage, builds each project of
# examples/ against it, as a PCL user would, and runs it: label_cloud and
# label_frame on a cloud the staged tool makes (a synthetic person's hull,
# written as a PCD of points), stages_multiview on that person's capture. Then: the
# package found from another prefix (relocated), pkg-config's flags, and the
# staged tool (its front end and full tool) using its own models.
# Usage: examples_against_install.sh BUILD SOURCE WORK
set -euo pipefail
build=$1 source=$2 work=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/stage" >"$work/install.log"
tool="$work/stage/bin/topopose"

echo "-- examples/label_cloud against $work/stage"
cmake -S "$source/examples/label_cloud" -B "$work/label_cloud" -DCMAKE_PREFIX_PATH="$work/stage" \
  -DCMAKE_BUILD_TYPE=Release >"$work/configure.log" 2>&1 || { cat "$work/configure.log"; fail "configure"; }
cmake --build "$work/label_cloud" -j2 >"$work/build.log" 2>&1 || { cat "$work/build.log"; fail "build"; }

"$tool" synth --model human --poses 1 --seed 3 --cameras 8 --overhead --quiet --out "$work/capture"
"$tool" hull --rig "$work/capture/rig.yaml" --frame 0 --grid 100 --out "$work/body.pcd" >/dev/null
"$work/label_cloud/label_cloud" "$work/body.pcd" human | tee "$work/label.txt"
grep -q '^matched: ' "$work/label.txt" || fail "label_cloud did not match the person"
# Seven parts, and head above neck above pelvis above the feet (z is up).
z() { awk -v p="$1" '$1 == p { print $4 }' "$work/label.txt"; }
[ "$(grep -cE '^  (head|neck|pelvis|hand_l|hand_r|foot_l|foot_r) ' "$work/label.txt")" = 7 ] ||
  fail "not the seven parts of the human"
awk -v h="$(z head)" -v n="$(z neck)" -v p="$(z pelvis)" -v l="$(z foot_l)" -v r="$(z foot_r)" \
  'BEGIN { exit !(h > n && n > p && p > l && p > r) }' || fail "the parts are not head over feet"

echo "-- examples/label_frame (the pipeline class)"
cmake -S "$source/examples/label_frame" -B "$work/label_frame" -DCMAKE_PREFIX_PATH="$work/stage" \
  -DCMAKE_BUILD_TYPE=Release >"$work/configure_frame.log" 2>&1 || { cat "$work/configure_frame.log"; fail "configure"; }
cmake --build "$work/label_frame" -j2 >"$work/build_frame.log" 2>&1 || { cat "$work/build_frame.log"; fail "build"; }
"$work/label_frame/label_frame" "$work/body.pcd" | tee "$work/frame.txt"
grep -q '^matched: ' "$work/frame.txt" || fail "label_frame did not match the person"
[ "$(grep -cE '^  (head|neck|pelvis|hand_l|hand_r|foot_l|foot_r) ' "$work/frame.txt")" = 7 ] ||
  fail "label_frame: not the seven parts of the human"
# A file that is not there: an error naming it, exit 1.
rc=0; "$work/label_frame/label_frame" "$work/nothere.pcd" 2>"$work/frame.err" || rc=$?
[ "$rc" = 1 ] && grep -qF "$work/nothere.pcd" "$work/frame.err" || fail "label_frame on a missing file (exit $rc)"

echo "-- examples/stages_multiview (each stage, a skeleton PCD and a picture)"
cmake -S "$source/examples/stages_multiview" -B "$work/stages_multiview" -DCMAKE_PREFIX_PATH="$work/stage" \
  -DCMAKE_BUILD_TYPE=Release >"$work/configure_stages.log" 2>&1 || { cat "$work/configure_stages.log"; fail "configure"; }
cmake --build "$work/stages_multiview" -j2 >"$work/build_stages.log" 2>&1 || { cat "$work/build_stages.log"; fail "build"; }
"$work/stages_multiview/stages_multiview" "$work/capture/rig.yaml" 0 "$work/stages" | tee "$work/stages.txt"
grep -q '^matched: ' "$work/stages.txt" || fail "stages_multiview did not match the person"
for f in hull.pcd skeleton.pcd frame.png; do [ -s "$work/stages/$f" ] || fail "stages_multiview wrote no $f"; done
[ "$(head -c 8 "$work/stages/frame.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "frame.png is not a PNG"
# The skeleton PCD reads back with the staged tool (its lattice travels with it).
"$tool" tree --in "$work/stages/skeleton.pcd" --hull "$work/stages/hull.pcd" --out "$work/stages/tree.json" >/dev/null ||
  fail "the staged tool cannot read the example's skeleton"

echo "-- the package moved to another prefix is found there"
mv "$work/stage" "$work/moved"
tool="$work/moved/bin/topopose"
cat >"$work/find.cmake" <<CMAKE
cmake_minimum_required(VERSION 3.16)
project(find_topopose LANGUAGES C CXX)
find_package(topopose 0.1 REQUIRED COMPONENTS matching)
if(NOT topopose_MODELS_DIR STREQUAL "$work/moved/share/topopose/models")
  message(FATAL_ERROR "topopose_MODELS_DIR is \${topopose_MODELS_DIR}")
endif()
get_target_property(inc topopose::matching INTERFACE_INCLUDE_DIRECTORIES)
if(NOT inc MATCHES "^$work/moved/include")
  message(FATAL_ERROR "topopose::matching includes \${inc}")
endif()
find_package(topopose 0.1 COMPONENTS nosuchpart QUIET)
if(topopose_FOUND)
  message(FATAL_ERROR "an unknown component was found")
endif()
CMAKE
mkdir -p "$work/find" && cp "$work/find.cmake" "$work/find/CMakeLists.txt"
cmake -S "$work/find" -B "$work/find/build" -DCMAKE_PREFIX_PATH="$work/moved" >"$work/find.log" 2>&1 ||
  { cat "$work/find.log"; fail "find_package from the moved prefix"; }

echo "-- pkg-config"
flags=$(PKG_CONFIG_PATH="$work/moved/lib/pkgconfig" pkg-config --cflags --libs topopose)
case "$flags" in *"-I$work/moved/lib/pkgconfig/../../include"*) ;; *) fail "pkg-config --cflags: $flags" ;; esac
case "$flags" in *-ltopopose_matching*-ltopopose_common*) ;; *) fail "pkg-config --libs: $flags" ;; esac

echo "-- the staged tool reads its own models"
"$tool" models | grep -qF "$work/moved/share/topopose/models/human.json" ||
  fail "the staged tool does not use its installed models"
# The full tool, which the front end runs for the other commands, is found
# in the moved prefix and uses the same models from libexec/topopose.
full="$work/moved/libexec/topopose/topopose-full"
[ -x "$full" ] || fail "no $full"
[ -f "$work/moved/libexec/topopose/topopose-render.so" ] || fail "no render plugin next to $full"
help=$("$tool" synth --help) || fail "topopose synth --help from the moved prefix"
case "$help" in *"topopose synth --model"*) ;; *) fail "the front end does not run the full tool" ;; esac
models=$("$full" models)
case "$models" in *"$work/moved/share/topopose/models/human.json"*) ;;
  *) fail "the staged full tool does not use its installed models" ;; esac
echo "ok"
