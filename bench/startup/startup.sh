#!/usr/bin/env bash
# Start-up time of the topopose tool per command: the median wall time of N
# starts of each of `--help`, `match --help`, `match` on a small tree (a
# human-shaped one written here), `run --help` and `render --help`, and the
# number of shared libraries each start maps (all of them, and VTK's). Run it
# on two builds (before and after a change) on the same, quiet machine.
# Usage: bench/startup/startup.sh [TOOL] [N]   (default build/apps/topopose/topopose, 21)
set -euo pipefail
tool=${1:-build/apps/topopose/topopose}
n=${2:-21}
[ -x "$tool" ] || { echo "no $tool: build first (cmake --build build)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# A pelvis-neck spine with a head, two arms and two legs (z up, metres).
cat >"$work/tree.json" <<'JSON'
{"vertices": [
  {"id": 0, "position": [0, 0, 1.0], "kind": "junction"},
  {"id": 1, "position": [0, 0, 1.45], "kind": "junction"},
  {"id": 2, "position": [0, 0, 1.7], "kind": "ending"},
  {"id": 3, "position": [-0.6, 0, 1.4], "kind": "ending"},
  {"id": 4, "position": [0.6, 0, 1.4], "kind": "ending"},
  {"id": 5, "position": [-0.15, 0, 0.05], "kind": "ending"},
  {"id": 6, "position": [0.15, 0, 0.05], "kind": "ending"}],
 "edges": [
  {"a": 0, "b": 1, "weight": 0.45}, {"a": 1, "b": 2, "weight": 0.25},
  {"a": 1, "b": 3, "weight": 0.6}, {"a": 1, "b": 4, "weight": 0.6},
  {"a": 0, "b": 5, "weight": 0.95}, {"a": 0, "b": 6, "weight": 0.95}]}
JSON

commands=("--help" "match --help" "match --model human --tree $work/tree.json --out $work/r.json"
          "run --help" "render --help")
labels=("--help" "match --help" "match (7-vertex tree)" "run --help" "render --help")

# Median of n wall times (ms) of one command line (bash's clock: no fork
# of its own in the time measured).
median_ms() {
  local args=$1 i t0 t1
  : >"$work/times"
  for ((i = 0; i < n; i++)); do
    t0=${EPOCHREALTIME/./}
    # shellcheck disable=SC2086
    "$tool" $args >/dev/null 2>&1 || { echo "failed: $tool $args" >&2; return 1; }
    t1=${EPOCHREALTIME/./}
    echo $((t1 - t0)) >>"$work/times"
  done
  sort -n "$work/times" | awk '{ v[NR] = $1 } END { printf "%.1f", v[int((NR + 1) / 2)] / 1000 }'
}

# Shared libraries the dynamic loader mapped for one command line, in every
# process image of it (the front end, then the full tool it becomes): all,
# and VTK's.
loaded() {
  rm -f "$work"/ld.*
  # shellcheck disable=SC2086
  LD_DEBUG=files LD_DEBUG_OUTPUT="$work/ld" "$tool" $1 >/dev/null 2>&1 || return 1
  cat "$work"/ld.* | grep -oE 'file=[^ ]+ +\[0\]; *generating link map' | awk '{print $1}' |
    sort -u >"$work/libs"
  printf "%d %d" "$(wc -l <"$work/libs")" "$(grep -c 'libvtk' "$work/libs" || true)"
}

echo "tool: $tool ($n starts per command, median wall time)"
printf "%-24s %10s %8s %6s\n" command "median ms" libraries vtk
for i in "${!commands[@]}"; do
  counts=$(loaded "${commands[$i]}") || { echo "failed: $tool ${commands[$i]}" >&2; exit 1; }
  read -r libs vtk <<<"$counts"
  ms=$(median_ms "${commands[$i]}")
  printf "%-24s %10s %8s %6s\n" "${labels[$i]}" "$ms" "$libs" "$vtk"
done
