#!/usr/bin/env python3
"""Paired comparison of moccd-eval runs on the same sequences (docs/moccd.md, "Ranking changes").

Usage: scripts/compare-runs.py [options] A.json [B.json ...]

Every report is a `moccd-eval --json` file; the first (A) is the reference, each further one is
compared against it (A alone: its figures only). Per run: the recognition rate (share of (sequence, point) pairs whose mean
error is under 12 cm, docs/results.md) with its 95 % bootstrap interval. For each run against A: the difference of the rates with a
95 % paired bootstrap interval (the sequences resampled with replacement, the same resamples for
every run and figure, fixed seed), the same per point, and the sequences whose pairs changed bucket
(those that crossed the 12 cm line marked; --all-changes also lists the other bucket changes), and
as a second opinion the exact sign test on the sequences whose sufficient pairs rose or fell.

A report's trace (`moccd-eval --trace`), found next to it as A.csv or A.json.csv, adds per frame
(scored frames, those with ground truth): the share with the worst point within 6 cm and 12 cm, the
frames with a valid pose while the worst point is more than 12 cm off (badvalid, the safety figure)
and valid within 12 cm (goodvalid), and the lost frames, each difference with its interval.

Options:
  --resamples N   bootstrap resamples (default 10000)
  --seed S        seed of the resampling (default 1)
  --no-trace      ignore trace files
  --all-changes   list every bucket change, not only the 12 cm crossings
Exit status 0, or 2 with a message on stderr for bad input (a missing or malformed file, reports
on different sequences, a trace that does not belong to its report).
"""
import csv
import json
import math
import os
import random
import sys

POINTS = ("p1", "p2", "p3")
BUCKETS = ("very good", "good", "satisfactory", "sufficient", "insufficient")
TRACE_FIGURES = ("fr6", "fr12", "badvalid", "goodvalid", "lost")


class BadInput(Exception):
    pass


def load_report(path):
    """{name: {"sufficient": {p: bool}, "bucket": {p: str}, "lost": int}} of the scored sequences."""
    try:
        with open(path) as f:
            report = json.load(f)
    except OSError as e:
        raise BadInput("%s: cannot read: %s" % (path, e.strerror))
    except ValueError as e:
        raise BadInput("%s: not JSON: %s" % (path, e))
    if not isinstance(report, dict) or not isinstance(report.get("sequences"), list):
        raise BadInput("%s: not a moccd-eval --json report (no 'sequences' list)" % path)
    sequences = {}
    for s in report["sequences"]:
        try:
            name = s["name"]
            if s.get("error") is not None or s["scored_frames"] == 0:
                continue  # as moccd-eval: a sequence without a score has no pairs
            buckets = {p: s["buckets"][p] for p in POINTS}
            lost = int(s["lost_frames"])
        except (KeyError, TypeError, ValueError):
            raise BadInput("%s: a sequence entry lacks name, scored_frames, buckets or lost_frames" % path)
        for p in POINTS:
            if buckets[p] not in BUCKETS:
                raise BadInput("%s: %s %s: unknown bucket '%s'" % (path, name, p, buckets[p]))
        if name in sequences:
            raise BadInput("%s: sequence '%s' twice" % (path, name))
        sequences[name] = {"bucket": buckets, "sufficient": {p: buckets[p] != "insufficient" for p in POINTS},
                           "lost": lost}
    if not sequences:
        raise BadInput("%s: no scored sequence" % path)
    # The rate recomputed here must be the tool's; else the file is not what this script reads.
    pairs = 3 * len(sequences)
    good = sum(v for s in sequences.values() for v in s["sufficient"].values())
    if "recognition_rate" in report and abs(report["recognition_rate"] - good / pairs) > 1e-6:
        raise BadInput("%s: recognition_rate %.4f does not match its sequences' buckets (%.4f)" %
                       (path, report["recognition_rate"], good / pairs))
    return report, sequences


def trace_of(path):
    stem = path[:-5] if path.endswith(".json") else path
    for candidate in (stem + ".csv", path + ".csv"):
        if os.path.isfile(candidate):
            return candidate
    return None


def load_trace(path, names):
    """Per sequence: scored frames and the counts of TRACE_FIGURES (lost over all frames)."""
    counts = {}
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            need = {"sequence", "pose_valid", "state"} | {"error_%s_m" % p for p in POINTS}
            if reader.fieldnames is None or not need <= set(reader.fieldnames):
                raise BadInput("%s: not a moccd-eval --trace file (columns %s needed)" %
                               (path, ", ".join(sorted(need))))
            for line, row in enumerate(reader, start=2):
                c = counts.setdefault(row["sequence"], dict.fromkeys(("scored",) + TRACE_FIGURES, 0))
                valid = row["pose_valid"] == "1"
                c["lost"] += row["state"] == "lost"
                if row["error_p1_m"] == "":
                    continue  # no ground truth in this frame
                try:
                    worst = max(float(row["error_%s_m" % p]) for p in POINTS)
                except ValueError:
                    raise BadInput("%s:%d: an error column is not a number" % (path, line))
                c["scored"] += 1
                c["fr6"] += worst < 0.06
                c["fr12"] += worst < 0.12
                c["badvalid"] += valid and worst > 0.12
                c["goodvalid"] += valid and worst <= 0.12
    except OSError as e:
        raise BadInput("%s: cannot read: %s" % (path, e.strerror))
    missing = sorted(set(names) - set(counts))
    if missing:
        raise BadInput("%s: no rows for %s (not the trace of its report?)" % (path, ", ".join(missing[:5])))
    return counts


def percentile(sorted_values, q):
    """Linear interpolation between closest ranks."""
    k = (len(sorted_values) - 1) * q
    lo = int(k)
    hi = min(lo + 1, len(sorted_values) - 1)
    return sorted_values[lo] + (sorted_values[hi] - sorted_values[lo]) * (k - lo)


def interval(values_a, values_b, weights, resamples):
    """95 % interval of sum(b - a) / sum(weight) over the resampled sequences."""
    diff = [b - a for a, b in zip(values_a, values_b)]
    stats = []
    for idx in resamples:
        w = sum(weights[i] for i in idx)
        stats.append(sum(diff[i] for i in idx) / w if w else 0.0)
    stats.sort()
    return percentile(stats, 0.025), percentile(stats, 0.975)


def sign_test(a, b):
    """Sequences whose sufficient pairs rose and fell, and the exact two-sided sign test's p."""
    up = sum(1 for x, y in zip(a, b) if y > x)
    down = sum(1 for x, y in zip(a, b) if y < x)
    m = up + down
    tail = sum(math.comb(m, k) for k in range(0, min(up, down) + 1)) / 2.0 ** m if m else 1.0
    return up, down, min(1.0, 2 * tail)


def pct(x):
    return "%+.1f" % (100 * x) if x else "0.0"


def main(argv):
    args = []
    resamples_n, seed, use_trace, all_changes = 10000, 1, True, False
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ("--resamples", "--seed"):
            if i + 1 >= len(argv):
                raise BadInput("%s needs a value" % a)
            try:
                value = int(argv[i + 1])
            except ValueError:
                raise BadInput("%s: '%s' is not a whole number" % (a, argv[i + 1]))
            if a == "--resamples":
                if value < 100:
                    raise BadInput("--resamples: at least 100")
                resamples_n = value
            else:
                seed = value
            i += 2
            continue
        if a == "--no-trace":
            use_trace = False
        elif a == "--all-changes":
            all_changes = True
        elif a in ("-h", "--help"):
            print(__doc__.strip())
            return 0
        elif a.startswith("--"):
            raise BadInput("unknown option %s" % a)
        else:
            args.append(a)
        i += 1
    if not args:
        raise BadInput("need a report (A.json [B.json ...]); see --help")

    runs = []
    for path in args:
        report, sequences = load_report(path)
        trace = trace_of(path) if use_trace else None
        runs.append({"path": path, "report": report, "seq": sequences, "trace_path": trace,
                     "trace": load_trace(trace, sequences) if trace else None})
    names = sorted(runs[0]["seq"])
    for r in runs[1:]:
        if sorted(r["seq"]) != names:
            only_a = sorted(set(names) - set(r["seq"]))
            only_b = sorted(set(r["seq"]) - set(names))
            raise BadInput("%s and %s are not on the same sequences (only in the first: %s; only in the second: %s)"
                           % (args[0], r["path"], ", ".join(only_a[:5]) or "-", ", ".join(only_b[:5]) or "-"))
    n = len(names)
    rng = random.Random(seed)
    resamples = [[rng.randrange(n) for _ in range(n)] for _ in range(resamples_n)]
    with_trace = all(r["trace"] is not None for r in runs)
    three = [3] * n
    one = [1] * n

    def sufficient(r, points=POINTS):
        return [sum(r["seq"][s]["sufficient"][p] for p in points) for s in names]

    def trace_counts(r, figure):
        return [r["trace"][s][figure] for s in names]

    print("%d sequences, %d pairs; 95 %% intervals from %d paired bootstrap resamples of the sequences (seed %d)"
          % (n, 3 * n, resamples_n, seed))
    zeros = [0] * n
    for k, r in enumerate(runs):
        rep = r["report"]
        good = sum(sufficient(r))
        rlo, rhi = interval(zeros, sufficient(r), three, resamples)  # the rate itself, resampled
        line = "%s %s: recognition %.1f %% [%.1f, %.1f] (%d of %d pairs)" % (
            "A" if k == 0 else "%c" % (ord("A") + k), r["path"], 100.0 * good / (3 * n), 100 * rlo, 100 * rhi, good, 3 * n)
        settings = rep.get("tracker_settings") or {}
        extra = ["filters %s" % ",".join(rep.get("filters", []))] if "filters" in rep else []
        if "cameras" in rep:
            extra.append("cameras %s" % ",".join(str(c) for c in rep["cameras"]))
        extra += ["%s=%s" % kv for kv in sorted(settings.items()) if kv[0] not in ("tracker.filters", "tracker.camera_mask")]
        print(line + "  [" + "; ".join(extra) + "]")
        if r["trace"] is not None:
            scored = sum(trace_counts(r, "scored"))
            print("    trace %s: %d scored frames, within 6 cm %.3f, within 12 cm %.3f, badvalid %d, goodvalid %d, lost %d"
                  % (r["trace_path"], scored, sum(trace_counts(r, "fr6")) / scored,
                     sum(trace_counts(r, "fr12")) / scored, sum(trace_counts(r, "badvalid")),
                     sum(trace_counts(r, "goodvalid")), sum(trace_counts(r, "lost"))))

    a = runs[0]
    summary = []
    for k, b in enumerate(runs[1:], start=1):
        label = "%c" % (ord("A") + k)
        print("\n%s - A (%s against %s)" % (label, b["path"], a["path"]))
        sa, sb = sufficient(a), sufficient(b)
        d = (sum(sb) - sum(sa)) / (3 * n)
        lo, hi = interval(sa, sb, three, resamples)
        verdict = "better" if lo > 0 else "worse" if hi < 0 else "no difference shown"
        print("  recognition %s points [%s, %s] (%s)" % (pct(d), pct(lo), pct(hi), verdict))
        gained = sum(1 for s in names for p in POINTS if b["seq"][s]["sufficient"][p] and not a["seq"][s]["sufficient"][p])
        lost_pairs = sum(1 for s in names for p in POINTS if a["seq"][s]["sufficient"][p] and not b["seq"][s]["sufficient"][p])
        up, down, p_sign = sign_test(sa, sb)
        print("  pairs: %d became sufficient, %d insufficient; sequences: %d gained, %d lost (sign test p = %.3f)"
              % (gained, lost_pairs, up, down, p_sign))
        for p in POINTS:
            pa, pb = sufficient(a, (p,)), sufficient(b, (p,))
            plo, phi = interval(pa, pb, one, resamples)
            print("  %s: %.1f %% -> %.1f %%, %s points [%s, %s]" % (p, 100.0 * sum(pa) / n, 100.0 * sum(pb) / n,
                                                                   pct((sum(pb) - sum(pa)) / n), pct(plo), pct(phi)))
        row = {"run": b["path"], "rate": sum(sb) / (3 * n), "d": d, "lo": lo, "hi": hi, "sign": (up, down, p_sign)}
        if a["trace"] is not None and b["trace"] is not None:
            scored_a, scored_b = trace_counts(a, "scored"), trace_counts(b, "scored")
            if scored_a != scored_b:
                raise BadInput("%s and %s: traces with different scored frames" % (a["trace_path"], b["trace_path"]))
            total = sum(scored_a)
            for figure in TRACE_FIGURES:
                fa, fb = trace_counts(a, figure), trace_counts(b, figure)
                if figure in ("fr6", "fr12"):
                    flo, fhi = interval(fa, fb, scored_a, resamples)
                    print("  frames %s: %.3f -> %.3f, %+.3f [%+.3f, %+.3f]" % (
                        "within 6 cm" if figure == "fr6" else "within 12 cm", sum(fa) / total, sum(fb) / total,
                        (sum(fb) - sum(fa)) / total, flo, fhi))
                else:
                    flo, fhi = interval(fa, fb, [1.0 / n] * n, resamples)  # the change of the total
                    print("  %s frames: %d -> %d, %+d [%+.0f, %+.0f]" % (figure, sum(fa), sum(fb), sum(fb) - sum(fa),
                                                                     flo, fhi))
                row[figure] = (sum(fb) - sum(fa), flo, fhi)
        changes = []
        for s in names:
            marks = []
            for p in POINTS:
                ba, bb = a["seq"][s]["bucket"][p], b["seq"][s]["bucket"][p]
                crossed = (ba == "insufficient") != (bb == "insufficient")
                if crossed or (all_changes and ba != bb):
                    marks.append("%s %s -> %s%s" % (p, ba, bb, " !" if crossed else ""))
            if marks:
                changes.append("    %s: %s" % (s, ", ".join(marks)))
        other = sum(1 for s in names for p in POINTS if a["seq"][s]["bucket"][p] != b["seq"][s]["bucket"][p]) - gained - lost_pairs
        print("  sequences with a pair across 12 cm (!)%s: %d" % (" or another bucket change" if all_changes else "",
                                                                  len(changes)))
        for c in changes:
            print(c)
        if not all_changes and other:
            print("    (%d other bucket changes within one side of 12 cm; --all-changes lists them)" % other)
        summary.append(row)

    if not summary:
        return 0
    print("\n| run | recognition | difference to A [95 %% interval] | sequences up / down (sign test p) |%s" %
          (" badvalid change [95 %] | within 12 cm change [95 %] |" if with_trace else ""))
    print("|---|---|---|---|%s" % ("---|---|" if with_trace else ""))
    print("| %s (A) | %.1f %% | | |%s" % (a["path"], 100.0 * sum(sufficient(a)) / (3 * n), " | |" if with_trace else ""))
    for row in summary:
        line = "| %s | %.1f %% | %s [%s, %s] | %d / %d (%.3f) |" % (
            row["run"], 100 * row["rate"], pct(row["d"]), pct(row["lo"]), pct(row["hi"]), *row["sign"])
        if with_trace:
            bv, fr = row["badvalid"], row["fr12"]
            line += " %+d [%+.0f, %+.0f] | %+.3f [%+.3f, %+.3f] |" % (bv[0], bv[1], bv[2], fr[0] / sum(trace_counts(a, "scored")),
                                                                   fr[1], fr[2])
        print(line)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except BadInput as e:
        print("compare-runs: %s" % e, file=sys.stderr)
        sys.exit(2)
