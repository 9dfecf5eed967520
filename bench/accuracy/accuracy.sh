#!/usr/bin/env bash
# Accuracy of topopose on the sets of bench/accuracy/sets.txt, before and
# after a change: each set's capture is generated once (with the after
# binary's synth, cached in the work folder by its settings), then every
# binary runs `topopose run` and `topopose eval` on it, and one table compares
# them (frames, matched, partial, aborted by reason, false positives, right
# frames, right extremities of partial frames), with the totals of the CMU
# 9-view sets against their targets, and WORK/accuracy.png plots the shares.
#
# Usage: bench/accuracy/accuracy.sh [--before BIN] [--after BIN] [--sets a,b,...]
#                                   [--work DIR] [--grid N|auto] [--keep]
#                                   [--before-args ARGS] [--after-args ARGS]
#   --before BIN  the topopose binary before the change (default: none, one
#                 column set)
#   --after BIN   the binary after the change (default: build/apps/topopose/topopose)
#   --synth BIN   the binary that generates the captures (default: the after
#                 binary); a fixed one measures changes of run alone on the
#                 same cached captures
#   --sets LIST   only these sets (names of sets.txt, comma separated)
#   --work DIR    work folder: captures (kept between calls), results, the
#                 table (accuracy.txt) and the plot (default:
#                 ${TMPDIR:-/tmp}/topopose-accuracy)
#   --grid N      grid of the sets that do not give one (default 100; auto:
#                 `run --grid auto`, fitted to the subject)
#   --keep        keep the results of run and eval (WORK/results); without
#                 it they are removed once read
#   --sets-file F another list of sets (default: sets.txt next to this script)
#   --before-args ARGS, --after-args ARGS
#                 more options of `topopose run` for one side (split at
#                 spaces), e.g. the same binary on both sides and
#                 --after-args "--check-grid 64" to measure an option; a
#                 --grid there is that side's (unless the set gives one)
# matplotlib (Debian python3-matplotlib) draws the plot; it is installed when
# missing: a dependency of this benchmark only, never of the tool.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"

abspath() { case "$1" in /*) echo "$1" ;; *) echo "$PWD/$1" ;; esac; }

before=
after="$root/build/apps/topopose/topopose"
only=
work="${TMPDIR:-/tmp}/topopose-accuracy"
grid=100
keep=0
sets_file="$here/sets.txt"
before_args=
after_args=
while [ $# -gt 0 ]; do
  case "$1" in
    --before) before="$(abspath "$2")"; shift 2 ;;
    --after) after="$(abspath "$2")"; shift 2 ;;
    --synth) synth_bin="$(abspath "$2")"; shift 2 ;;
    --sets) only="$2"; shift 2 ;;
    --work) work="$(abspath "$2")"; shift 2 ;;
    --grid) grid="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    --sets-file) sets_file="$(abspath "$2")"; shift 2 ;;
    --before-args) before_args="$2"; shift 2 ;;
    --after-args) after_args="$2"; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "accuracy: unknown argument $1 (see --help)" >&2; exit 1 ;;
  esac
done
synth_bin="${synth_bin:-$after}"
for b in "$after" "$synth_bin" ${before:+"$before"}; do
  [ -x "$b" ] || { echo "accuracy: $b is not an executable" >&2; exit 1; }
done
[ -f "$sets_file" ] || { echo "accuracy: no $sets_file" >&2; exit 1; }
case "$grid" in auto) ;; ''|*[!0-9]*) echo "accuracy: --grid wants a number or auto" >&2; exit 1 ;; esac

# Debian's interpreter: python3-matplotlib installs there (a pyenv or venv
# python3 first on PATH would not see it). PYTHON overrides.
py="${PYTHON:-/usr/bin/python3}"
[ -x "$py" ] || py="$(command -v python3)"

cd "$root"   # the paths of sets.txt are relative to the repository root
# The captures are cached by the synth tool's build: the front end and the
# full tool next to it, which holds synth.
synth_full="$(dirname "$(readlink -f "$synth_bin")")/topopose-full"
synth_id="$(cat "$synth_bin" $( [ -e "$synth_full" ] && echo "$synth_full") | sha1sum | cut -c1-16)"
mkdir -p "$work/captures" "$work/results"
manifest="$work/manifest.tsv"
: >"$manifest"
say() { echo "accuracy: $*" >&2; }
trim() { local s="$1"; s="${s#"${s%%[![:space:]]*}"}"; echo "${s%"${s##*[![:space:]]}"}"; }
# The last line of a command's stderr, for the table's notes.
# (CLI11's "Run with --help" hint is not the reason.)
last_line() { grep -v -e '^[[:space:]]*$' -e '^Run with --help' "$1" 2>/dev/null | tail -n 1 | tr '\t' ' ' | cut -c1-160 || true; }

# An exit status in words.
status_text() {
  if [ "$1" -gt 128 ]; then
    local sig=$(( $1 - 128 ))
    if [ "$sig" = 11 ]; then echo "killed by signal 11 (segmentation fault)"; else echo "killed by signal $sig"; fi
  else
    echo "exit status $1"
  fi
}

# Files that a set reads (arguments that look like data paths; a,b lists of
# --cloud are split): the first one that is absent, if any.
missing_file() {
  local a f
  for a in "$@"; do
    case "$a" in -*) continue ;; esac
    for f in ${a//,/ }; do
      case "$f" in
        *.bvh|*.pcd|*.ply|*.yaml|*.json) [ -e "$f" ] || { echo "$f"; return; } ;;
      esac
    done
  done
}

# Copies of the binaries: a rebuild during the run must not mix two builds.
mkdir -p "$work/bin"
# A tool is the front end `topopose` and the full tool it runs, found next
# to it (the build tree) or in ../libexec/topopose (an install), with the
# render plugin: all are copied together, the full tool next to the copy.
stage_tool() {  # stage_tool BIN SIDE: prints the copy's path
  local src dir d f
  src="$(readlink -f "$1")"; dir="$work/bin/$2"
  rm -rf "$dir"; mkdir -p "$dir"
  cp "$src" "$dir/topopose"
  for d in "$(dirname "$src")" "$(dirname "$src")/../libexec/topopose"; do
    for f in topopose-full topopose-render.so; do
      if [ -e "$d/$f" ] && [ ! -e "$dir/$f" ]; then cp "$d/$f" "$dir/"; fi
    done
  done
  echo "$dir/topopose"
}
after="$(stage_tool "$after" after)"
if [ -n "$before" ]; then before="$(stage_tool "$before" before)"; fi

synth_help="$("$synth_bin" synth --help 2>&1 || true)"
sides=(after)
[ -n "$before" ] && sides=(before after)
declare -A wanted=()
if [ -n "$only" ]; then for n in ${only//,/ }; do wanted[$n]=1; done; fi
declare -A seen=()

while IFS= read -r line || [ -n "$line" ]; do
  case "$(trim "$line")" in ''|'#'*) continue ;; esac
  IFS='|' read -r name synth model runargs <<<"$line"
  name="$(trim "$name")"; synth="$(trim "$synth")"; model="$(trim "$model")"; runargs="$(trim "${runargs:-}")"
  seen[$name]=1
  if [ -n "$only" ] && [ -z "${wanted[$name]:-}" ]; then continue; fi
  read -r -a sargs <<<"$synth"
  read -r -a rargs <<<"$runargs"
  [ "$synth" = "-" ] && sargs=()
  gone="$(missing_file "${sargs[@]}" "${rargs[@]}")"
  if [ -n "$gone" ]; then
    say "$name: skipped: $gone is absent"
    printf '%s\t-\tskipped\t\t\t%s\t%s\n' "$name" "$model" "$gone is absent" >>"$manifest"
    continue
  fi

  truth=
  if [ "$synth" != "-" ]; then
    # The capture, generated once per settings and synth binary (a change to
    # synth changes the subject), and kept in the work folder.
    key="$(printf '%s\n%s\n%s\n' "$model" "$synth" "$synth_id" | sha1sum | cut -c1-10)"
    cap="$work/captures/$name-$key"
    if [ ! -f "$cap/rig.yaml" ] && [ ! -f "$cap/depth_rig.yaml" ]; then
      # Options this synth does not know yet: say so plainly.
      unknown=
      for a in "${sargs[@]}"; do
        case "$a" in --*) grep -q -- "$a\b" <<<"$synth_help" || unknown="$unknown $a" ;; esac
      done
      say "$name: generating the capture (synth $synth)"
      rm -rf "$cap.tmp"
      if ! "$synth_bin" synth --model "$model" "${sargs[@]}" --quiet --out "$cap.tmp" 2>"$work/synth-$name.err" >/dev/null; then
        why="$(last_line "$work/synth-$name.err")"
        [ -n "$unknown" ] && why="this synth has no${unknown}: $why"
        say "$name: NOT GENERATED: synth failed: $why"
        printf '%s\t-\tsynth_failed\t\t\t%s\t%s\n' "$name" "$model" "$why" >>"$manifest"
        rm -rf "$cap.tmp"
        continue
      fi
      printf 'model %s\nsynth %s\n' "$model" "$synth" >"$cap.tmp/settings.txt"
      rm -f "$work/synth-$name.err"
      mv "$cap.tmp" "$cap"
    else
      say "$name: capture cached ($cap)"
    fi
    if [ -f "$cap/depth_rig.yaml" ]; then
      rargs=(--depth-rig "$cap/depth_rig.yaml" "${rargs[@]}")
    else
      rargs=(--rig "$cap/rig.yaml" "${rargs[@]}")
    fi
    truth="$cap/truth"
  fi
  set_grid=0
  printf '%s\n' "${rargs[@]}" | grep -qx -- '--grid' && set_grid=1

  for side in "${sides[@]}"; do
    bin="$after"; extra="$after_args"
    [ "$side" = before ] && bin="$before" && extra="$before_args"
    read -r -a xargs_side <<<"$extra"
    # --grid: the set's, else the side's own (--after-args "--grid auto"),
    # else this script's.
    if [ "$set_grid" = 0 ] && ! printf '%s\n' "${xargs_side[@]}" | grep -qx -- '--grid'; then
      xargs_side+=(--grid "$grid")
    fi
    out="$work/results/$name/$side"
    rm -rf "$out"; mkdir -p "$out"
    say "$name: $side: run ${rargs[*]} ${xargs_side[*]}"
    rc=0
    ( exec "$bin" run --model "$model" "${rargs[@]}" "${xargs_side[@]}" --quiet --force --threads 2 --out "$out" ) 2>"$out/run.err" || rc=$?
    if [ "$rc" != 0 ]; then
      why="$(status_text "$rc")"; msg="$(last_line "$out/run.err")"; [ -z "$msg" ] || why="$why: $msg"
      say "$name: $side: run failed: $why"
      printf '%s\t%s\trun_failed\t%s\t\t%s\t%s\n' "$name" "$side" "$out" "$model" "$why" >>"$manifest"
      continue
    fi
    if [ -n "$truth" ]; then
      rc=0
      ( exec "$bin" eval --results "$out" --truth "$truth" ) >"$out/eval.txt" 2>"$out/eval.err" || rc=$?
      if [ "$rc" != 0 ]; then
        why="$(status_text "$rc")"; msg="$(last_line "$out/eval.err")"; [ -z "$msg" ] || why="$why: $msg"
        say "$name: $side: eval failed: $why"
        printf '%s\t%s\teval_failed\t%s\t%s\t%s\t%s\n' "$name" "$side" "$out" "$truth" "$model" "$why" >>"$manifest"
        continue
      fi
    fi
    printf '%s\t%s\tok\t%s\t%s\t%s\t\n' "$name" "$side" "$out" "$truth" "$model" >>"$manifest"
  done
done <"$sets_file"

if [ -n "$only" ]; then
  for n in ${only//,/ }; do [ -n "${seen[$n]:-}" ] || say "no set $n in $sets_file"; done
fi

# The plot's library (the table does not need it).
if ! "$py" -c "import matplotlib" 2>/dev/null; then
  SUDO=
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
  say "installing python3-matplotlib (Debian) for the plot"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get install -y -qq --no-install-recommends python3-matplotlib >/dev/null || say "could not install python3-matplotlib: no plot"
fi

"$py" "$here/report.py" --manifest "$manifest" --root "$root" --sides "${sides[*]}" \
  --plot "$work/accuracy.png" | tee "$work/accuracy.txt"
[ "$keep" = 1 ] || rm -rf "$work/results"
echo "(table: $work/accuracy.txt; plot: $work/accuracy.png)"
