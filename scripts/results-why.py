#!/usr/bin/env python3
"""The figures of docs/results-why.md, counted over `moccd-eval` outputs (no tracking here).

Usage:
  scripts/results-why.py still SUITE
      the score of reporting the coarse initial pose (sequence.yaml `init`) on every frame
  scripts/results-why.py flips BEFORE.json AFTER.json
      the (sequence, point) pairs that change in or out of the insufficient bucket
  scripts/results-why.py bank TRACE.csv BANK.csv
      per filter of the bank (`--bank-trace`): the error of its start (the prediction) after a
      frame whose estimate was within 6 cm; the starts more than 50 cm off; the sequences whose
      worst point ever passes 50 cm; how often the Winner-Takes-All took a fit worse than another
  scripts/results-why.py person TRACE.csv REPORT.json
      the insufficient pairs, lost frames and median confirmation and separation per rendered
      person (clothing), with the frames within 6 and 12 cm and how many of them were lost
  scripts/results-why.py configuration TRACE.csv REPORT.json
      per hand configuration (the third part of a suite's sequence names, e.g. r17_screw_pointing_p1):
      the pairs whose mean error is under 12 cm, the valid frames, those more than 12 cm off and,
      of them, those where only the fingertip p3 is
  scripts/results-why.py window TRACE.csv BANK.csv SEQUENCE FIRST LAST
      frame by frame: state, winner, rule, errors, and per filter its start and fit error (worst
      point, cm), confirmation and distance from its start
  scripts/results-why.py onset TRACE.csv REPORT.json
      per insufficient (sequence, point) pair: the first frame from which the point stays more
      than 12 cm off for 5 frames, the state and confirmation there, and the sequence's states
  scripts/results-why.py first TRACE.csv [PF_TRACE.csv]
      per sequence: the error of the first fit against the coarse pose it started from
"""
import collections
import csv
import json
import math
import os
import re
import statistics
import sys

POINTS = ("p1", "p2", "p3")

# The rendered person of each entry of the standard and validation suites (src/render/
# benchmark_suite.cpp, by entry number) and its clothing (src/render/persons.cpp).
PERSON_OF_ENTRY = {1: 0, 2: 1, 3: 2, 4: 3, 5: 0, 6: 1, 7: 2, 8: 3, 9: 1, 10: 0, 11: 3, 12: 2,
                   13: 0, 14: 2}
PERSONS = ("p1, striped sleeve to 90 % of the forearm", "p2, checked sleeve to 42 %",
           "p3, bare forearm", "p4, light knit sleeve to 68 %")


def read_trace(path):
    runs = collections.OrderedDict()
    for row in csv.DictReader(open(path)):
        runs.setdefault(row["sequence"], []).append(row)
    return runs


def read_bank(path):
    bank = collections.defaultdict(lambda: collections.defaultdict(list))
    for row in csv.DictReader(open(path)):
        bank[row["sequence"]][int(row["frame"])].append(row)
    return bank


def worst(row, prefix="error_"):
    values = [row[prefix + p + "_m"] for p in POINTS]
    return max(float(v) for v in values) if values[0] else None


def quantile(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))] if values else float("nan")


def limb_points(phi, forearm, hand):
    """Paper eq. (5), (6): p2 = p1 + Rz(beta1) Ry(alpha1) l_forearm [1,0,0]^T, p3 likewise."""
    def direction(alpha, beta):
        return [math.cos(beta) * math.cos(alpha), math.sin(beta) * math.cos(alpha), -math.sin(alpha)]
    p1 = phi[:3]
    u = direction(phi[3], phi[4])
    p2 = [p1[i] + forearm * u[i] for i in range(3)]
    v = direction(phi[5], phi[6])
    p3 = [p2[i] + hand * v[i] for i in range(3)]
    return [p1, p2, p3]


def still(suite):
    kept = total = 0
    for name in sorted(os.listdir(suite)):
        text = open(os.path.join(suite, name, "sequence.yaml")).read()
        phi = [float(x) for x in re.search(r"init: \[(.*?)\]", text).group(1).split(",")]
        forearm = float(re.search(r"forearm_length: ([\d.]+)", text).group(1))
        hand = float(re.search(r"hand_length: ([\d.]+)", text).group(1))
        pose = limb_points(phi, forearm, hand)
        errors = [[], [], []]
        for row in csv.DictReader(open(os.path.join(suite, name, "groundtruth.csv"))):
            for k, p in enumerate(POINTS):
                errors[k].append(math.dist(pose[k], [float(row["%s_%s" % (p, a)]) for a in "xyz"]))
        means = [100 * statistics.mean(e) for e in errors]
        kept += sum(m < 12 for m in means)
        total += 3
        print("%-26s frame 0 %4.1f/%4.1f/%4.1f cm, mean %5.1f/%5.1f/%5.1f cm" %
              (name, *[100 * e[0] for e in errors], *means))
    print("recognition of the coarse pose held on every frame: %.1f %% (%d of %d pairs)" %
          (100.0 * kept / total, kept, total))


def flips(before_path, after_path):
    def load(path):
        return {s["name"]: s["mean_error_m"] for s in json.load(open(path))["sequences"]}
    before, after = load(before_path), load(after_path)
    lost = gained = 0
    for name in before:
        for p in POINTS:
            a, b = before[name][p] >= 0.12, after[name][p] >= 0.12
            if a != b:
                print("%-26s %s %6.1f -> %6.1f cm  %s" %
                      (name, p, 100 * before[name][p], 100 * after[name][p],
                       "becomes insufficient" if b else "no longer insufficient"))
                lost += b
                gained += a
    print("pairs: %d become insufficient, %d are no longer insufficient" % (lost, gained))


def bank_figures(trace_path, bank_path):
    trace, bank = read_trace(trace_path), read_bank(bank_path)

    def worst_cm(row, kind):
        return 100 * max(float(row["%s_error_%s_m" % (kind, p)]) for p in POINTS)

    after_good = collections.defaultdict(list)
    far_starts = collections.Counter()
    picked_worse = [0, 0, 0]  # frames with several usable fits; winner > 1 cm, > 5 cm worse
    far_sequences = []
    for name, rows in trace.items():
        top = max(worst(r) or 0 for r in rows)
        if top > 0.5:
            far_sequences.append("%s %.0f" % (name[:3], 100 * top))
        for i, row in enumerate(rows):
            instances = bank[name][int(row["frame"])]
            if not instances or not instances[0]["start_error_p1_m"]:
                continue
            for b in instances:
                if worst_cm(b, "start") > 50:
                    far_starts[b["model"]] += 1
            fresh = len(instances) > 1 and len({b["start_error_p1_m"] for b in instances}) == 1
            before = rows[i - 1] if i > 0 else None
            if (before is not None and not fresh and worst(before) is not None and
                    worst(before) < 0.06 and before["state"] != "lost"):
                for b in instances:
                    after_good[b["model"]].append(worst_cm(b, "start"))
            usable = [b for b in instances if b["usable"] == "1"]
            won = [b for b in usable if b["won"] == "1"]
            if len(usable) > 1 and won:
                best = min(worst_cm(b, "fit") for b in usable)
                picked_worse[0] += 1
                picked_worse[1] += worst_cm(won[0], "fit") > best + 1
                picked_worse[2] += worst_cm(won[0], "fit") > best + 5
    print("start error (worst point) after a frame whose estimate was within 6 cm and not lost:")
    for model, v in after_good.items():
        print("  %s: median %.1f cm, 90th percentile %.1f cm, largest %.1f cm (%d frames)" %
              (model, statistics.median(v), quantile(v, 0.9), max(v), len(v)))
    print("instance starts more than 50 cm off: %s" %
          ", ".join("%s %d" % (m, n) for m, n in far_starts.items()))
    print("sequences whose worst point ever passes 50 cm: %d (%s)" %
          (len(far_sequences), ", ".join(far_sequences)))
    print("frames with more than one usable fit: %d; the winner's fit more than 1 cm worse than the "
          "best fit: %d, more than 5 cm: %d" % tuple(picked_worse))


def person(trace_path, report_path):
    trace = read_trace(trace_path)
    report = json.load(open(report_path))
    for index, label in enumerate(PERSONS):
        sequences = [s for s in report["sequences"] if PERSON_OF_ENTRY[int(s["name"][1:3])] == index]
        insufficient = sum(s["mean_error_m"][p] >= 0.12 for s in sequences for p in POINTS)
        rows = [r for s in sequences for r in trace[s["name"]]]
        within6 = [r for r in rows if worst(r) is not None and worst(r) < 0.06]
        within12 = [r for r in rows if worst(r) is not None and worst(r) < 0.12]
        print("%s (%s): insufficient %d of %d pairs; lost %d of %d frames; confirmation median "
              "%.2f, separation median %.2f; frames within 6 cm %d (lost %d), within 12 cm %d "
              "(lost %d)" %
              (label, ",".join(s["name"][:3] for s in sequences), insufficient, 3 * len(sequences),
               sum(r["state"] == "lost" for r in rows), len(rows),
               statistics.median(float(r["confirmation"]) for r in rows),
               statistics.median(float(r["separation"]) for r in rows), len(within6),
               sum(r["state"] == "lost" for r in within6), len(within12),
               sum(r["state"] == "lost" for r in within12)))


def configuration(trace_path, report_path):
    trace = read_trace(trace_path)
    report = json.load(open(report_path))
    by_configuration = collections.OrderedDict()
    for s in sorted(report["sequences"], key=lambda s: s["name"].split("_")[2]):
        by_configuration.setdefault(s["name"].split("_")[2], []).append(s)
    print("| configuration | pairs under 12 cm | valid frames | valid while more than 12 cm off "
          "| of them only p3 |")
    print("|---|---|---|---|---|")
    for name, sequences in by_configuration.items():
        under = sum(s["mean_error_m"][p] is not None and s["mean_error_m"][p] < 0.12
                    for s in sequences for p in POINTS)
        valid = [r for s in sequences for r in trace[s["name"]]
                 if r["pose_valid"] == "1" and worst(r) is not None]
        off = [r for r in valid if worst(r) > 0.12]
        only_p3 = [r for r in off if max(float(r["error_%s_m" % p]) for p in POINTS[:2]) <= 0.12]
        print("| %s | %d of %d | %d | %d | %d |" %
              (name, under, 3 * len(sequences), len(valid), len(off), len(only_p3)))


def window(trace_path, bank_path, sequence, first, last):
    trace, bank = read_trace(trace_path), read_bank(bank_path)
    name = next(n for n in trace if n.startswith(sequence))
    print("frame state    winner rule             conf  error p1/p2/p3 [cm] | per filter (* won): "
          "start and fit error (worst point, cm), confirmation, distance from its start")
    for row in trace[name][first:last + 1]:
        instances = bank[name][int(row["frame"])]
        parts = []
        for b in instances:
            parts.append("%s%s start %5.1f fit %5.1f c %.2f d %4.1f" %
                         (b["model"], "*" if b["won"] == "1" else " ",
                          100 * max(float(b["start_error_%s_m" % p]) for p in POINTS),
                          100 * max(float(b["fit_error_%s_m" % p]) for p in POINTS),
                          float(b["confirmation"]), float(b["distance"])))
        print("%5s %-8s %-6s %-16s %.2f %5.1f %5.1f %5.1f | %s" %
              (row["frame"], row["state"], row["winner_model"], row["rule"],
               float(row["confirmation"]),
               *[100 * float(row["error_%s_m" % p]) for p in POINTS], " | ".join(parts)))


def onset(trace_path, report_path):
    trace = read_trace(trace_path)
    for sequence in json.load(open(report_path))["sequences"]:
        name = sequence["name"]
        bad = [p for p in POINTS if sequence["mean_error_m"][p] >= 0.12]
        if not bad:
            continue
        rows = trace[name]
        confirmation = [float(r["confirmation"]) for r in rows]
        states = collections.Counter(r["state"] for r in rows)
        print("%s: insufficient %s; states %s; confirmation at most %.2f, >= 0.4 in %d frames, "
              ">= 0.6 in %d" % (name, " ".join(bad), dict(states), max(confirmation),
                                sum(c >= 0.4 for c in confirmation),
                                sum(c >= 0.6 for c in confirmation)))
        for p in bad:
            errors = [float(r["error_%s_m" % p]) if r["error_%s_m" % p] else 0.0 for r in rows]
            start = next((i for i in range(len(errors))
                          if all(e > 0.12 for e in errors[i:i + 5])), None)
            if start is None:
                print("  %s: never more than 12 cm off for 5 frames in a row" % p)
                continue
            r = rows[start]
            print("  %s: from frame %s (state %s, confirmation %.2f, winner %s, errors %s cm)" %
                  (p, r["frame"], r["state"], float(r["confirmation"]), r["winner_model"] or "-",
                   " / ".join("%.1f" % (100 * float(r["error_%s_m" % q])) for q in POINTS)))


def first(trace_path, pf_path=None):
    trace = read_trace(trace_path)
    pf = read_trace(pf_path) if pf_path else {}
    for name, rows in trace.items():
        row = rows[0]
        line = "%-26s first fit %5.1f/%5.1f/%5.1f cm, confirmation %.2f" % (
            name, *[100 * float(row["error_%s_m" % p]) for p in POINTS], float(row["confirmation"]))
        if name in pf:
            line += "; pf frame 0 %5.1f/%5.1f/%5.1f cm" % tuple(
                100 * float(pf[name][0]["error_%s_m" % p]) for p in POINTS)
        print(line)


def main():
    commands = {"still": (still, 1), "flips": (flips, 2), "bank": (bank_figures, 2),
                "person": (person, 2), "configuration": (configuration, 2), "window": (window, 5),
                "onset": (onset, 2),
                "first": (first, 1)}
    if len(sys.argv) < 2 or sys.argv[1] not in commands:
        sys.stderr.write(__doc__)
        return 2
    function, count = commands[sys.argv[1]]
    args = sys.argv[2:]
    if not (count <= len(args) <= count + (1 if sys.argv[1] == "first" else 0)):
        sys.stderr.write(__doc__)
        return 2
    if sys.argv[1] == "window":
        args = args[:3] + [int(args[3]), int(args[4])]
    function(*args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
