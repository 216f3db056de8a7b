#!/usr/bin/env python3
"""Per-frame figures of a tracker run from `moccd-eval --trace FILE`: where and how a track fails.

Usage: scripts/trace-report.py TRACE.csv SUITE_DIR

Prints, over all frames with ground truth: the share of frames whose worst point is within 6 and
12 cm; the frames reported valid (tracking or degraded) while more than 12 cm off (the safety
figure of issue 11) and those valid within 12 and 6 cm (what a stricter validity gives up); and
per sequence the frames more than 12 cm off, the median error of p1 along the depth axis of
camera 0 (the axis a small-baseline rig sees worst) and the median error of the hand's tilt out
of the image plane (which decides p3 on such a rig). SUITE_DIR holds the sequences (ground truth
and rig) the trace was made on.
"""
import csv
import math
import os
import statistics
import sys

POINTS = ("p1", "p2", "p3")


def read_truth(path):
    truth = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            truth[int(row["frame"])] = [[float(row["%s_%s" % (p, a)]) for a in "xyz"] for p in POINTS]
    return truth


def camera0_axis(rig_path):
    """The optical axis of camera 0 in world coordinates: the third row of R in T_cam_world."""
    text = open(rig_path).read()
    start = text.index("T_cam_world:") + len("T_cam_world:")
    numbers = text[start:text.index("]", start)].replace("[", " ").replace(",", " ").split()
    m = [float(x) for x in numbers[:12]]
    return (m[8], m[9], m[10])


def tilt_deg(a, b, axis):
    """Angle of the segment a->b out of the plane perpendicular to `axis` (degrees)."""
    v = [b[i] - a[i] for i in range(3)]
    s = sum(v[i] * axis[i] for i in range(3)) / math.hypot(*v)
    return math.degrees(math.asin(max(-1.0, min(1.0, s))))


def main():
    if len(sys.argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    trace_path, suite = sys.argv[1], sys.argv[2]
    rows = list(csv.DictReader(open(trace_path)))
    per_sequence = {}
    totals = {"frames": 0, "within6": 0, "within12": 0, "valid_off": {"tracking": 0, "degraded": 0},
              "valid_within12": 0, "valid_within6": 0}
    cache = {}
    for row in rows:
        if not row["error_p1_m"]:
            continue
        name = row["sequence"]
        if name not in cache:
            base = os.path.join(suite, name)
            cache[name] = (read_truth(os.path.join(base, "groundtruth.csv")),
                           camera0_axis(os.path.join(base, "rig.yaml")))
        truth_of, axis = cache[name]
        truth = truth_of[int(row["frame"])]
        est = [[float(row["%s_%s" % (p, a)]) for a in "xyz"] for p in POINTS]
        worst = max(float(row["error_%s_m" % p]) for p in POINTS)
        totals["frames"] += 1
        totals["within6"] += worst < 0.06
        totals["within12"] += worst < 0.12
        if row["pose_valid"] == "1":
            if worst > 0.12:
                totals["valid_off"][row["state"]] += 1
            else:
                totals["valid_within12"] += 1
                totals["valid_within6"] += worst < 0.06
        s = per_sequence.setdefault(name, {"frames": 0, "off": 0, "depth": [], "hand_tilt": []})
        s["frames"] += 1
        s["off"] += worst > 0.12
        s["depth"].append(sum((est[0][i] - truth[0][i]) * axis[i] for i in range(3)))
        s["hand_tilt"].append(abs(tilt_deg(est[1], est[2], axis) - tilt_deg(truth[1], truth[2], axis)))
    n = max(1, totals["frames"])
    print("frames %d: worst point within 6 cm %.1f %%, within 12 cm %.1f %%" %
          (totals["frames"], 100.0 * totals["within6"] / n, 100.0 * totals["within12"] / n))
    print("reported valid while more than 12 cm off: %d (tracking %d, degraded %d)" %
          (sum(totals["valid_off"].values()), totals["valid_off"]["tracking"], totals["valid_off"]["degraded"]))
    print("reported valid within 12 cm: %d (within 6 cm: %d)" % (totals["valid_within12"], totals["valid_within6"]))
    print("%-28s %6s %6s %18s %20s" % ("sequence", "frames", ">12cm", "p1 depth err [cm]", "hand tilt err [deg]"))
    for name in sorted(per_sequence):
        s = per_sequence[name]
        print("%-28s %6d %6d %18.1f %20.1f" % (name, s["frames"], s["off"],
                                              100 * statistics.median(s["depth"]),
                                              statistics.median(s["hand_tilt"])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
