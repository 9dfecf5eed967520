#!/usr/bin/env python3
"""Table and plot of bench/accuracy/accuracy.sh.

Reads the manifest written by accuracy.sh (one line per set and binary:
name, side, state, results folder, truth folder, model, note), the
OUT/eval.json of every run (FORMATS.md section 4) and, where eval.json lacks
something (partial frames, real data without truth), the frame files
OUT/frames/<frame>.json (section 3). Prints one table, the totals of the CMU
9-view sets against their targets, the four numbers summed over every set
with truth, and draws the plot when matplotlib is there.
"""
import argparse
import fnmatch
import itertools
import json
import math
import os
import sys

# Sets whose totals are checked against the targets.
TOTALS_PATTERN = "cmu_*_9v"
TARGET_FP = 0.05         # false positives <= 5% of matched frames
TARGET_FOUND = 0.90      # matched + partial >= 90% of frames
TARGET_PARTIAL = 0.95    # labelled extremities of partial frames >= 95% right

REASONS = {
    "input_error": "input",
    "empty_hull": "empty",
    "hull_touches_border": "border",
    "skeleton_has_cycle": "cycle",
    "tree_too_large": "large",
    "distance_above_threshold": "dist",
    "constraints_unsatisfiable": "constr",
    "ambiguous": "ambig",
}


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def frame_files(out):
    d = os.path.join(out, "frames")
    if not os.path.isdir(d):
        return []
    res = []
    for n in sorted(os.listdir(d)):
        if n.endswith(".json"):
            r = load_json(os.path.join(d, n))
            if r is not None:
                res.append(r)
    return res


class Model:
    """Extremities (leaves of the model tree, not the end of an infinite limb)
    and symmetric groups of a model, from data/models/<name>.json or a file."""

    def __init__(self, root, name):
        path = name if name.endswith(".json") else os.path.join(root, "data", "models", name + ".json")
        m = load_json(path) or {}
        degree, infinite = {}, set()
        for e in m.get("edges", []):
            for p in (e["a"], e["b"]):
                degree[p] = degree.get(p, 0) + 1
            if e.get("length") == "inf":
                infinite.update((e["a"], e["b"]))
        self.extremities = {p for p, d in degree.items() if d == 1 and p not in infinite}
        self.groups = [g for g in m.get("symmetric", [])]
        self.known = bool(m)


def partial_extremities(frames, truth_dir, model):
    """(labelled, right) extremities over the partial frames, scored as
    topopose eval does: tolerance 10% of the largest distance between two
    truth parts of the frame, symmetric groups compared as a set."""
    labelled = right = 0
    for r in frames:
        if r.get("status") != "partial":
            continue
        t = load_json(os.path.join(truth_dir, "%d.json" % r["frame"]))
        if not t:
            continue
        truth = {k: v for k, v in t.get("parts", {}).items()}
        pts = list(truth.values())
        tol = 0.1 * max((math.dist(a, b) for a, b in itertools.combinations(pts, 2)), default=0.0)
        got = {p["name"]: p["position"] for p in r.get("parts", []) if p["name"] in model.extremities}
        done = set()
        for g in model.groups:
            mine = [p for p in g if p in got]
            cands = [p for p in g if p in truth]
            done.update(g)
            if not mine:
                continue
            labelled += len(mine)
            best = 0
            for perm in itertools.permutations(cands, min(len(mine), len(cands))):
                best = max(best, sum(math.dist(got[p], truth[q]) <= tol for p, q in zip(mine, perm)))
            right += best
        for p, pos in got.items():
            if p in done:
                continue
            labelled += 1
            if p in truth and math.dist(pos, truth[p]) <= tol:
                right += 1
    return labelled, right


def measure(out, truth_dir, model_name, root):
    frames = frame_files(out)
    ev = load_json(os.path.join(out, "eval.json")) if truth_dir else None
    m = {"truth": ev is not None}
    by_status, by_reason = {}, {}
    for r in frames:
        s = r.get("status", "matched" if r.get("parts") else "aborted")
        by_status[s] = by_status.get(s, 0) + 1
        if s == "aborted":
            k = r.get("reason") or "?"
            by_reason[k] = by_reason.get(k, 0) + 1
    ev = ev or {}
    m["frames"] = ev.get("frames", len(frames))
    m["matched"] = ev.get("matched", by_status.get("matched", 0))
    m["partial"] = ev.get("partial", by_status.get("partial", 0))
    m["aborted_by_reason"] = ev.get("aborted_by_reason") or by_reason
    m["aborted"] = sum(m["aborted_by_reason"].values())
    m["fp"] = ev.get("false_positives", 0)
    if "partial_extremities_labelled" in ev:
        m["p_lab"] = ev.get("partial_extremities_labelled", 0)
        m["p_right"] = ev.get("partial_extremities_right", 0)
    elif truth_dir and m["partial"]:
        m["p_lab"], m["p_right"] = partial_extremities(frames, truth_dir, Model(root, model_name))
    else:
        m["p_lab"] = m["p_right"] = 0
    return m


def pct(a, b):
    return "%.1f%%" % (100.0 * a / b) if b else "-"


def cells(m):
    if m is None:
        return None
    ab = " ".join("%s%d" % (REASONS.get(k, k), v) for k, v in sorted(m["aborted_by_reason"].items(), key=lambda kv: -kv[1]))
    c = [str(m["frames"]), str(m["matched"]), str(m["partial"]),
         str(m["aborted"]) + (" " + ab if ab else "")]
    if m["truth"]:
        c += ["%d %s" % (m["fp"], pct(m["fp"], m["matched"]) if m["matched"] else "-"),
              pct(m["matched"] - m["fp"], m["frames"]),
              "%d/%d %s" % (m["p_right"], m["p_lab"], pct(m["p_right"], m["p_lab"])) if m["p_lab"] else "-"]
    else:
        c += ["no truth", "-", "-"]
    return c


class Span(str):
    """A cell of a set that has no result: its text spans the binary's columns."""


HEAD = ["frames", "matched", "partial", "aborted", "fp", "right", "partial ext"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--manifest", required=True)
    ap.add_argument("--root", required=True)
    ap.add_argument("--sides", default="after")
    ap.add_argument("--plot")
    a = ap.parse_args()
    sides = a.sides.split()

    order, rows, notes = [], {}, []
    with open(a.manifest) as f:
        for line in f:
            name, side, state, out, truth, model, note = (line.rstrip("\n").split("\t") + [""] * 7)[:7]
            if name not in rows:
                order.append(name)
                rows[name] = {}
            if state == "ok":
                rows[name][side] = measure(out, truth, model, a.root)
            else:
                what = {"skipped": "skipped", "synth_failed": "not generated",
                        "run_failed": "run failed", "eval_failed": "eval failed"}[state]
                notes.append("%s%s: %s: %s" % (name, "" if side == "-" else " (" + side + ")", what, note))
                for s in (sides if side == "-" else [side]):
                    rows[name][s] = what

    # The table: per set, a group of columns per binary.
    table = [[""] + sum(([s] + [""] * (len(HEAD) - 1) for s in sides), []),
             ["set"] + HEAD * len(sides)]
    for name in order:
        row = [name]
        for s in sides:
            v = rows[name].get(s)
            if isinstance(v, dict):
                row += cells(v)
            else:
                row += [Span("(" + (v or "?") + ")")] + [Span("")] * (len(HEAD) - 1)
        table.append(row)
    ncol = len(table[0])
    width = [max(len(r[i]) for r in table if not isinstance(r[i], Span)) for i in range(ncol)]
    starts = [1 + len(HEAD) * k for k in range(len(sides))]
    for r in table:
        line = r[0].ljust(width[0])
        for st in starts:
            group = r[st:st + len(HEAD)]
            if isinstance(group[0], Span):
                gw = sum(width[st:st + len(HEAD)]) + 2 * (len(HEAD) - 1)
                line += "  | " + str(group[0]).ljust(gw)
            else:
                line += "  | " + "  ".join(c.ljust(width[st + i]) for i, c in enumerate(group))
        print(line.rstrip())

    # Totals of the CMU 9-view sets against the targets.
    print()
    cmu = [n for n in order if fnmatch.fnmatch(n, TOTALS_PATTERN)]
    print("totals of the CMU 9-view sets (%s), targets: false positives <= %d%% of matched, "
          "matched + partial >= %d%% of frames, partial extremities >= %d%% right:"
          % (TOTALS_PATTERN, TARGET_FP * 100, TARGET_FOUND * 100, TARGET_PARTIAL * 100))
    for s in sides:
        ran = [rows[n][s] for n in cmu if isinstance(rows[n].get(s), dict)]
        if not ran:
            print("  %-6s no CMU 9-view set ran (of %d listed)" % (s, len(cmu)))
            continue
        t = {k: sum(m[k] for m in ran) for k in ("frames", "matched", "partial", "fp", "p_lab", "p_right", "aborted")}
        ok = lambda good: "ok" if good else "FAIL"
        fp = ("%d = %s of matched %s" % (t["fp"], pct(t["fp"], t["matched"]), ok(t["fp"] <= TARGET_FP * t["matched"]))
              if t["matched"] else "no matched frame FAIL")
        found = t["matched"] + t["partial"]
        fd = "%d = %s of frames %s" % (found, pct(found, t["frames"]), ok(found >= TARGET_FOUND * t["frames"]))
        pe = ("%d/%d = %s right %s" % (t["p_right"], t["p_lab"], pct(t["p_right"], t["p_lab"]),
                                       ok(t["p_right"] >= TARGET_PARTIAL * t["p_lab"]))
              if t["p_lab"] else "no partial frame (n/a)")
        print("  %-6s %d sets, %d frames: fp %s; matched+partial %s; partial ext %s"
              % (s, len(ran), t["frames"], fp, fd, pe))

    # The four numbers over every set with truth that ran.
    print()
    print("totals of every set with truth (the four numbers: matched, partial, aborted, wrong among matched):")
    for s in sides:
        ran = [rows[n][s] for n in order if isinstance(rows[n].get(s), dict) and rows[n][s]["truth"]]
        if not ran:
            print("  %-6s no set with truth ran" % s)
            continue
        t = {k: sum(m[k] for m in ran) for k in ("frames", "matched", "partial", "aborted", "fp", "p_lab", "p_right")}
        print("  %-6s %d sets, %d frames: matched %d, partial %d, aborted %d; wrong among matched %d = %s; "
              "right %d; partial ext %d/%d = %s right"
              % (s, len(ran), t["frames"], t["matched"], t["partial"], t["aborted"], t["fp"],
                 pct(t["fp"], t["matched"]), t["matched"] - t["fp"], t["p_right"], t["p_lab"],
                 pct(t["p_right"], t["p_lab"])))

    if notes:
        print()
        for n in notes:
            print("note: " + n)
    print()
    print("fp: matched frames with an extremity out of tolerance or missing (%% of matched); right: matched "
          "and not fp, %% of frames; partial ext: right/labelled extremities of the partial frames; "
          "aborted: count, then by reason (%s)."
          % ", ".join("%s=%s" % (v, k) for k, v in REASONS.items()))

    if a.plot:
        plot(a.plot, order, rows, sides)


def plot(path, order, rows, sides):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import matplotlib.patches
    except ImportError:
        print("(no matplotlib: no plot)", file=sys.stderr)
        return
    kinds = [("right", "#2e8b57"), ("wrong (false positive)", "#d62728"),
             ("matched, no truth", "#7fa7d0"), ("partial", "#f0b030"), ("aborted", "#a0a0a0")]
    bars, labels, gaps = [], [], []
    y = 0.0
    for name in order:
        for k, s in enumerate(sides):
            m = rows[name].get(s)
            lab = "%s  %s" % (name, s) if k == 0 else s
            if len(sides) == 1:
                lab = name
            if isinstance(m, dict) and m["frames"]:
                n = float(m["frames"])
                if m["truth"]:
                    v = [(m["matched"] - m["fp"]) / n, m["fp"] / n, 0.0]
                else:
                    v = [0.0, 0.0, m["matched"] / n]
                v += [m["partial"] / n, m["aborted"] / n]
                bars.append((y, v, None))
            else:
                bars.append((y, None, "(%s)" % (m if isinstance(m, str) else "no result")))
            labels.append((y, lab))
            y += 1.0
        gaps.append(y - 0.5)
        y += 0.6
    fig, ax = plt.subplots(figsize=(10, 0.28 * y + 1.6))
    for yy, v, text in bars:
        if v is None:
            ax.text(0.01, yy, text, va="center", fontsize=7, color="#555555")
            continue
        left = 0.0
        for (kind, colour), w in zip(kinds, v):
            if w > 0:
                ax.barh(yy, w, left=left, height=0.85, color=colour, edgecolor="white", linewidth=0.4)
            left += w
    ax.set_yticks([p for p, _ in labels])
    ax.set_yticklabels([l for _, l in labels], fontsize=7)
    ax.invert_yaxis()
    ax.set_xlim(0, 1)
    ax.set_xticks([0, 0.25, 0.5, 0.75, 1.0])
    ax.set_xticklabels(["0", "25%", "50%", "75%", "100%"])
    ax.set_xlabel("share of the frames of the set")
    ax.set_ylim(y - 0.5, -0.7)
    for g in gaps[:-1]:
        ax.axhline(g + 0.3, color="#dddddd", linewidth=0.6)
    handles = [matplotlib.patches.Patch(color=c, label=k) for k, c in kinds]
    ax.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=5, fontsize=7, frameon=False)
    title = "topopose accuracy per set" + (": %s" % " / ".join(sides) if len(sides) > 1 else "")
    ax.set_title(title, fontsize=9, pad=18)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    print("(plot: %s)" % path, file=sys.stderr)


if __name__ == "__main__":
    main()
