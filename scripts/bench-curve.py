#!/usr/bin/env python3
"""Writes the accuracy/speed section of docs/performance.md from the runs of scripts/bench-curve.sh.

Every figure comes from the moccd-eval reports (JSON) and traces (CSV) in --dir; the sentence under
the table is computed from them by the rule it states.
"""
import argparse
import csv
import importlib.util
import json
import os
import statistics

# Which keys the rows sweep, in the order of the table, and the name a reader knows them by.
PARAMETERS = (("samples_per_camera", "K (samples_per_camera)"),
              ("max_half_window", "window (max_half_window)"),
              ("max_iterations", "iterations (max_iterations)"))
# A setting keeps the default's accuracy when its recognition rate is not below the default's and
# its shares within 6 cm and within 12 cm are at most this many percentage points below.
SHARE_SLACK_PP = 0.5


def read_keys(path):
    """key=value lines, as scripts/bench-report.py reads the other raw results of bench.sh."""
    spec = importlib.util.spec_from_file_location(
        "bench_report", os.path.join(os.path.dirname(os.path.abspath(__file__)), "bench-report.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.read_keys(path)


def row_figures(d, name):
    with open(os.path.join(d, name + ".json")) as f:
        report = json.load(f)
    errors, iterations = [], []
    with open(os.path.join(d, name + ".csv")) as f:
        for r in csv.DictReader(f):
            iterations.append(int(r["iterations"]))
            for p in ("p1", "p2", "p3"):
                if r[f"error_{p}_m"] != "":
                    errors.append(float(r[f"error_{p}_m"]))
    means = [s["mean_error_m"][p] for s in report["sequences"] if s["error"] is None
             for p in ("p1", "p2", "p3") if s["mean_error_m"][p] is not None]
    return {
        "config": report["tracker_config"],
        "rate": report["recognition_rate"],
        "within6": sum(e < 0.06 for e in errors) / len(errors) if errors else 0.0,
        "within12": sum(e < 0.12 for e in errors) / len(errors) if errors else 0.0,
        "pairs": len(errors),
        "mean_cm": 100 * statistics.mean(means) if means else float("nan"),
        "lost": report["lost_frames"],
        "frames": report["frames"],
        "iterations": statistics.mean(iterations) if iterations else 0.0,
        "ms": report["ms_per_frame"],
    }


def keeps(row, default):
    return (row["rate"] >= default["rate"]
            and 100 * (default["within6"] - row["within6"]) <= SHARE_SLACK_PP
            and 100 * (default["within12"] - row["within12"]) <= SHARE_SLACK_PP)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    d = args.dir
    meta = read_keys(os.path.join(d, "meta.txt"))
    L = []
    w = L.append
    w("## Accuracy against speed")
    w("")
    names, loads = [], {}
    if os.path.exists(os.path.join(d, "rows.txt")):
        with open(os.path.join(d, "rows.txt")) as f:
            for line in f:
                name, load = line.split()
                names.append(name)
                loads[name] = load
    if "default" not in names:
        w(f"Not measured: no complete sequence in `{meta.get('suite', '?')}` (scripts/make-benchmark.sh, "
          "or `scripts/bench.sh --suite DIR`).")
        w("")
        with open(args.out, "w") as f:
            f.write("\n".join(L))
        return
    rows = {name: row_figures(d, name) for name in names}
    default = rows["default"]
    threads = meta.get("threads", "?")
    w(f"The standard suite ({meta.get('suite_sequences', '?')} sequences of `{meta.get('suite', '?')}`, "
      f"{default['frames']} frames) evaluated by `moccd-eval --filters ca,cv,cp --threads {threads}` "
      "(`scripts/bench-curve.sh`) once with the defaults and once for each other value of one "
      "parameter, the rest at their defaults (`--set tracker.moccd.KEY=VALUE`). Recognition rate as "
      "moccd-eval scores it (sequence-point pairs not insufficient); within 6 cm and 12 cm: the share "
      f"of the {default['pairs']} (frame, point) pairs with ground truth whose estimate lies closer "
      "than that to the truth (`--trace`, every frame, lost or not); mean error: over the sequences "
      "and points; iterations: the winning instance's, a frame; time: the median of the tracking "
      f"step over every frame of that run (`ms_per_frame`), {threads} sequence(s) at a time on this "
      f"machine, one run a row (load average {meta.get('load_start', '?')} at start, "
      f"{meta.get('load_end', '?')} at end; the 1-minute figure at each row's start is in the table).")
    w("")
    w("| setting | recognition rate | within 6 cm | within 12 cm | mean error | lost frames "
      "| iterations a frame | median ms a frame | load |")
    w("|---|---|---|---|---|---|---|---|---|")

    def line(label, r, name):
        w(f"| {label} | {100 * r['rate']:.1f} % | {100 * r['within6']:.1f} % | {100 * r['within12']:.1f} % "
          f"| {r['mean_cm']:.2f} cm | {r['lost']} | {r['iterations']:.1f} | {r['ms']:.2f} | {loads[name]} |")

    dc = default["config"]
    default_values = ", ".join(f"{key} {dc['tracker.moccd.' + key]}" for key, _ in PARAMETERS)
    line(f"**default** ({default_values})", default, "default")
    swept = []  # (key, value, name)
    for key, label in PARAMETERS:
        for name in names:
            if name.startswith(key + "="):
                swept.append((key, int(name.split("=", 1)[1]), name))
    swept.sort(key=lambda e: ([k for k, _ in PARAMETERS].index(e[0]), e[1]))
    labels = dict(PARAMETERS)
    for key, value, name in swept:
        line(f"{labels[key]} = {value}", rows[name], name)
    w("")

    # The reading of the curve, from the numbers by the rule it states.
    kept = [(rows[name]["ms"], key, value, name) for key, value, name in swept if keeps(rows[name], default)]
    rule = (f"recognition rate not below the default's {100 * default['rate']:.1f} %, shares within 6 cm "
            f"and 12 cm at most {SHARE_SLACK_PP} percentage points below its {100 * default['within6']:.1f} % "
            f"and {100 * default['within12']:.1f} %")
    cheaper = [k for k in kept if k[0] < default["ms"]]
    if cheaper:
        ms, key, value, name = min(cheaper)
        text = (f"Reading: of the settings tried, the cheapest that keeps the default's accuracy ({rule}) is "
                f"{key} = {value}, at {ms:.2f} ms a frame against the default's {default['ms']:.2f} ms "
                f"({100 * (1 - ms / default['ms']):.0f} % less).")
    else:
        text = (f"Reading: none of the settings tried keeps the default's accuracy ({rule}) at a lower "
                f"median time than the default's {default['ms']:.2f} ms a frame.")
        faster = [(rows[name]["rate"], rows[name]["within12"], key, value, name) for key, value, name in swept
                  if rows[name]["ms"] < default["ms"]]
        if faster:
            rate, within12, key, value, name = max(faster)
            text += (f" The most accurate of the faster ones is {key} = {value}: {100 * rate:.1f} % recognition "
                     f"and {100 * within12:.1f} % within 12 cm at {rows[name]['ms']:.2f} ms a frame "
                     f"({100 * (1 - rows[name]['ms'] / default['ms']):.0f} % less time).")
    per = []
    for key, label in PARAMETERS:
        values = sorted((value, rows[name]["ms"]) for k, value, name in swept
                        if k == key and keeps(rows[name], default))
        lowest = values[0] if values and values[0][0] < dc["tracker.moccd." + key] else None
        per.append(f"{label.split(' ')[0]} down to {lowest[0]} ({lowest[1]:.2f} ms)" if lowest
                   else f"{label.split(' ')[0]} not below the default {dc['tracker.moccd.' + key]}")
    text += " Per parameter, the lowest value tried that keeps it: " + "; ".join(per) + "."
    text += " Each time is from one run, under the load shown."
    w(text)
    w("")
    with open(args.out, "w") as f:
        f.write("\n".join(L))


if __name__ == "__main__":
    main()
