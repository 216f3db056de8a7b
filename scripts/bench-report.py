#!/usr/bin/env python3
"""Writes docs/performance.md from the raw results scripts/bench.sh leaves in build/bench.

Only figures found in those files appear in the report; anything missing is said to be missing.
Spreads are over the repetitions of a benchmark: median, and min to max in brackets.
"""
import argparse
import json
import os
import re
import statistics

UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
# How far apart the frame benchmark's medians at the start and the end of a run may lie before the
# report says the host's speed moved during it: above the +8 % of the quiet run of 2026-12-25
# (3.86 and 4.19 ms), below the -34 % of the run minutes before it that the host slowed (5.6 ms
# at the start, 3.69 ms when the benchmark was run again, the same instruction counts).
HOST_MOVED = 0.10


def read_keys(path):
    values = {}
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                if "=" in line:
                    key, value = line.rstrip("\n").split("=", 1)
                    values[key] = value
    return values


class Bench:
    def __init__(self, path):
        with open(path) as f:
            data = json.load(f)
        self.context = data["context"]
        self.runs = {}
        for b in data["benchmarks"]:
            if b.get("run_type") == "iteration" and not b.get("error_occurred"):
                self.runs.setdefault(b["run_name"], []).append(b)
        for entries in self.runs.values():
            entries.sort(key=lambda e: e.get("repetition_index", 0))

    def has(self, name):
        return name in self.runs

    def seconds(self, name, clock, counter=None):
        """Per repetition: time of one benchmark iteration, divided by a counter if given."""
        out = []
        for e in self.runs.get(name, []):
            t = e[clock + "_time"] * UNIT[e["time_unit"]]
            out.append(t / e[counter] if counter else t)
        return out

    def counter(self, name, key):
        entries = self.runs.get(name, [])
        return entries[0][key] if entries and key in entries[0] else None


def spread(values):
    if not values:
        return None
    return statistics.median(values), min(values), max(values)


def fmt_time(s):
    if s is None:
        return "n/a"
    a = abs(s)
    if a >= 1:
        return f"{s:.3g} s"
    if a >= 1e-3:
        return f"{s * 1e3:.3g} ms"
    if a >= 1e-6:
        return f"{s * 1e6:.3g} us"
    return f"{s * 1e9:.3g} ns"


def fmt_spread(values, f=fmt_time):
    s = spread(values)
    if s is None:
        return "not measured"
    return f"{f(s[0])} [{f(s[1])} to {f(s[2])}]"


def fmt_ns(x):
    return f"{x * 1e9:.1f} ns"


def linear_fit(xs, ys):
    """Least squares y = a + b x; returns a, b, R^2 and the largest residual relative to y."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    a = my - b * mx
    ss_res = sum((y - a - b * x) ** 2 for x, y in zip(xs, ys))
    ss_tot = sum((y - my) ** 2 for y in ys)
    worst = max(abs(y - a - b * x) / y for x, y in zip(xs, ys))
    return a, b, 1 - ss_res / ss_tot if ss_tot > 0 else 1.0, worst


def callgrind_total(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        for line in f:
            m = re.match(r"^(summary|totals):\s+(\d+)", line)
            if m:
                return int(m.group(2))
    return None


def callgrind_functions(path, count):
    rows = []
    if not os.path.exists(path):
        return rows
    pattern = re.compile(r"^\s*([\d,]+) \(\s*([\d.]+)%\)\s+(.*)$")
    with open(path) as f:
        for line in f:
            m = pattern.match(line)
            if not m or "PROGRAM TOTALS" in line:
                continue
            name = re.sub(r"^\S*?:", "", m.group(3), count=1) if m.group(3).startswith("???:") else m.group(3)
            name = re.sub(r"\s+\[[^\]]*\]$", "", name)
            rows.append((int(m.group(1).replace(",", "")), float(m.group(2)), name))
    return rows[:count]


def read_csv_rows(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        header = f.readline().rstrip("\n").split(",")
        return [dict(zip(header, line.rstrip("\n").split(","))) for line in f if line.strip()]


def precision_results(d):
    """The float-against-double runs of scripts/bench.sh (build/bench/precision), or None."""
    p = os.path.join(d, "precision")
    if not os.path.isdir(p):
        return None
    r = {"cpu": {}, "info": {}, "rows": {}, "eval": {}}
    for kind in ("double", "float"):
        r["cpu"][kind] = []
        for rnd in (1, 2, 3):
            info = read_keys(os.path.join(p, f"{kind}.{rnd}.txt"))
            if "cpu_median_ms" in info:
                r["cpu"][kind].append(float(info["cpu_median_ms"]) * 1e-3)
                r["info"][kind] = info
        r["rows"][kind] = read_csv_rows(os.path.join(p, f"{kind}.1.csv"))
        path = os.path.join(p, f"eval.{kind}.json")
        if os.path.exists(path):
            r["eval"][kind] = json.load(open(path))
    r["ir_float"] = callgrind_total(os.path.join(p, "callgrind.float.3.out"))
    r["suite"] = read_keys(os.path.join(p, "suite.txt"))
    return r


def mean_point_errors(report):
    """Mean over the scored sequences of each point's mean error (m)."""
    out = {}
    for seq in report.get("sequences", []):
        for point, value in (seq.get("mean_error_m") or {}).items():
            if value is not None:
                out.setdefault(point, []).append(value)
    return {k: sum(v) / len(v) for k, v in out.items()}


def short_name(name, width=90):
    return name if len(name) <= width else name[: width - 3] + "..."


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", required=True)
    ap.add_argument("--compile-commands", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    d = args.dir
    meta = read_keys(os.path.join(d, "meta.txt"))
    bench = Bench(os.path.join(d, "bench.json"))
    frame3_cpu = bench.seconds("BM_TrackerFrame/3", "cpu", "frames")
    # The same benchmark rerun at the end (bench.sh): whether the host's speed held during the run.
    end_path = os.path.join(d, "bench-end.json")
    frame3_end = Bench(end_path).seconds("BM_TrackerFrame/3", "cpu", "frames") if os.path.exists(end_path) else []
    med_end = spread(frame3_end)
    med = spread(frame3_cpu)
    # The end's median against the start's, and whether the host's speed moved between them.
    host_change = med_end[0] / med[0] - 1 if med and med_end else None
    host_moved = host_change is not None and abs(host_change) > HOST_MOVED
    ctx = bench.context
    long_run = read_keys(os.path.join(d, "long_run.txt"))
    aarch64 = read_keys(os.path.join(d, "aarch64.3.txt"))
    heap = []
    heap_path = os.path.join(d, "heap_tests.txt")
    if os.path.exists(heap_path):
        heap = [line.strip() for line in open(heap_path) if line.strip()]

    flags = "unknown"
    if os.path.exists(args.compile_commands):
        for entry in json.load(open(args.compile_commands)):
            if entry["file"].endswith("src/core/moccd.cpp"):
                words = entry["command"].split()
                flags = " ".join(w for w in words[1:] if w.startswith(("-O", "-D", "-f", "-m", "-std", "-g")))
                break

    L = []
    w = L.append
    w("# Performance: measured cost of the tracker")
    w("")
    w("Generated by `scripts/bench.sh` (the figures come from that script only; rerun it to refresh")
    w("them). Raw results: `build/bench/` (`bench.json` of Google Benchmark, `long_run.csv`, callgrind")
    w("outputs). Issue 10 defines the targets.")
    w("")
    w("## Machine and build")
    w("")
    w(f"- Run: {meta.get('started', '?')} to {meta.get('finished', '?')}, commit {meta.get('commit', '?')}.")
    w(f"- CPU: {meta.get('cpu_model', '?')}, {meta.get('cpus', '?')} logical CPUs "
      f"({meta.get('threads_per_core', '?')} thread per core), {ctx.get('mhz_per_cpu', '?')} MHz as reported.")
    w(f"- Load average (1, 5, 15 min): {meta.get('load_start', '?')} at the start, {meta.get('load_end', '?')} "
      "at the end. The cores are shared with other users' builds and runs, so the wall time includes time other "
      "processes held the core; the CPU time (of the benchmark's thread) is the cost of the code and is the "
      "figure compared with the targets, except where wall time is the point (the long run's jitter, the "
      "parallel speedup). This is a virtual machine: time the hypervisor gives to other guests can still "
      "count as CPU time, so even the CPU times move with the load; the instruction counts do not.")
    if host_change is not None:
        w(f"- The host's speed during the run: the three-filter frame benchmark (`BM_TrackerFrame/3`) took "
          f"{fmt_spread(frame3_cpu)} CPU a frame at the start and {fmt_spread(frame3_end)} at the end, "
          f"{100 * host_change:+.0f} %, the same code on the same input. "
          + (f"The medians differ by more than {100 * HOST_MOVED:.0f} %: the host's speed moved during the run, "
             "and the times below carry that move (the load average does not see the hypervisor's other "
             "guests; the instruction counts do not move)."
             if host_moved else f"The medians are within {100 * HOST_MOVED:.0f} %: the host's speed held."))
    w(f"- Compiler: {meta.get('compiler', '?')}; flags of the core (host preset, Release): `{flags}`.")
    w(f"- Google Benchmark {meta.get('benchmark_library', '?')} (Debian's package, itself built as "
      f"'{ctx.get('library_build_type', '?')}'; that concerns the harness, not the code measured), "
      f"{meta.get('repetitions', '?')} repetitions of every benchmark, each at least 0.5 s or a fixed count.")
    w(f"- Input: the rendered sequence `{meta.get('sequence', '?')}` of the short suite (`moccd-render --suite short "
      f"--sequence {meta.get('sequence', '?')}`, fixed seed, 3 VGA cameras), {ctx.get('bench_frames', '?')} frame "
      "sets read once through the file HAL into memory. The MOCCD benchmarks fit the "
      f"{ctx.get('bench_fit_inputs', '?')} starts (frame, instance) that the default three-filter tracker gives "
      "its instances on frames 1 to the end, with its constant prior covariance, where the default fit is usable. "
      "The geometry benchmarks use their own scene (64 random poses, fixed seed, real lens distortion).")
    w("")

    # --- Targets ---
    frame3_wall = bench.seconds("BM_TrackerFrame/3", "real", "frames")
    # One more iteration: the slope of CPU time against window pixels over the fits with 1, 2 and 4
    # iterations. On this shared VM a repetition is sometimes slowed as a whole (neighbours), so the
    # slope is taken over each benchmark's fastest repetition (the least disturbed) and, for
    # comparison, over the medians.
    slopes = {}
    names = [f"BM_MoccdFitIterations/{n}" for n in (1, 2, 4)]
    if all(bench.has(n) for n in names):
        pixels = [bench.counter(n, "pixels") / bench.counter(n, "fits") for n in names]
        for how, pick in (("fastest", min), ("median", statistics.median)):
            times = [pick(bench.seconds(n, "cpu", "fits")) for n in names]
            slopes[how] = linear_fit(pixels, times)[1]
    whole_fit_px = bench.seconds("BM_MoccdFit", "cpu", "pixels")
    par = {}
    for filters in (2, 3):
        one = bench.seconds(f"BM_TrackerParallel/{filters}/1/real_time", "real")
        two = bench.seconds(f"BM_TrackerParallel/{filters}/2/real_time", "real")
        if one and two:
            par[filters] = [a / b for a, b in zip(one, two)]

    w("## The targets of issue 10")
    w("")
    share3 = bench.counter("BM_TrackerFrame/3", "tracking_share")
    w("One core of this host, three VGA cameras, the three-filter variant {ca, cv, cp}, the tracker's current "
      "default settings (`TrackerConfig`, `MoccdParams`). The issue asks for the settings that reach the "
      "evaluation's accuracy; at these defaults "
      + (f"{100 * share3:.0f} % of this sequence's frames end in state tracking, " if share3 is not None else "")
      + "so read the figures as the cost of the current settings, and rerun this script when they change.")
    w("")
    w("| target | measured | met |")
    w("|---|---|---|")
    if med:
        screen = spread(bench.seconds("BM_CameraScreen/0", "cpu"))
        screen_text = (f"; the daemon's camera screen adds {fmt_time(screen[0])} CPU a set before it "
                       "(`BM_CameraScreen/0`, under Every benchmark)" if screen else "")
        verdict = 'yes' if med[0] <= 5e-3 else f'no, {med[0] / 5e-3:.1f} times the target'
        end_text = ""
        if host_change is not None:
            end_text = (f"; the same benchmark at the end of the run: {fmt_spread(frame3_end)}, "
                        f"{100 * host_change:+.0f} %")
            if host_moved and (med_end[0] <= 5e-3) != (med[0] <= 5e-3):
                verdict += (f" (at the end of the run {'yes' if med_end[0] <= 5e-3 else 'no'}: "
                            "the host's speed moved, see Machine and build)")
        w(f"| median frame time <= 5 ms (aim 2 ms) | {fmt_spread(frame3_cpu)} CPU a frame (wall {fmt_spread(frame3_wall)}; "
          f"`Tracker::step`{screen_text}{end_text}) | {verdict} |")
    if slopes:
        m = slopes["fastest"]
        # A fit with more iterations that took less time says the run was disturbed (or the fits
        # differ in more than their pixels): the slope then measures nothing, and the target is
        # not shown met.
        if m > 0 and slopes["median"] > 0:
            verdict = 'yes' if m <= 10e-9 else f'no, {m / 10e-9:.1f} times the target'
            measured = (f"{fmt_ns(m)} a window pixel for one more iteration (slope of the fits with 1, 2 "
                        f"and 4 iterations against their window pixels, fastest repetitions; over the "
                        f"medians {fmt_ns(slopes['median'])})")
        else:
            verdict = 'not measured in this run'
            measured = (f"no figure: the slope of the fits with 1, 2 and 4 iterations against their window "
                        f"pixels came out {fmt_ns(m)} (fastest repetitions; medians {fmt_ns(slopes['median'])}), "
                        f"so a fit with more iterations took less time and the slope measures nothing")
        w(f"| <= 10 ns per pixel per iteration inside the MOCCD | {measured}; the whole default fit, "
          f"everything included: {fmt_spread(whole_fit_px, fmt_ns)} a window pixel of an evaluation "
          f"| {verdict} |")
    if long_run:
        over = int(long_run.get("wall_frames_over_3x_median", "-1"))
        w(f"| no frame over 3 times the median in a long run | {long_run.get('frames')} frames: "
          f"{over} over 3x the median (wall {long_run.get('wall_median_ms')} ms, max {long_run.get('wall_max_ms')} ms; "
          f"CPU median {long_run.get('cpu_median_ms')} ms, max {long_run.get('cpu_max_ms')} ms, "
          f"{long_run.get('cpu_frames_over_3x_median')} over 3x) | {'yes' if over == 0 else 'no'} |")
    if heap:
        all_pass = all(h.endswith("passed") for h in heap)
        w(f"| zero heap allocations per frame | proven by the no-heap tests, run by this script at this commit: "
          f"{'; '.join(heap)} (and, not run here, DaemonPipeline.EveryFrameInOrderAndNoHeapInTheSteadyState, "
          f"Contour.ComputeDoesNotAllocateForThreeCameras) | {'yes' if all_pass else 'no'} |")
    for filters in (3, 2):
        if filters in par:
            ideal = 1.5 if filters == 3 else 2.0
            s = spread(par[filters])
            w(f"| near-linear speedup of the instances on 2 cores ({filters} instances) | "
              f"{fmt_spread(par[filters], lambda x: f'{x:.2f}x')} (wall time, 2 threads against 1; "
              f"{filters} equal jobs on 2 threads can reach at most {ideal:.1f}x) | "
              f"{'yes' if s[0] >= 0.85 * ideal else 'no'} (see the control below) |")
    w(f"| working memory reported, frame pool separate | see [Working memory](#working-memory) | yes |")
    prec = precision_results(d)
    if prec and prec["cpu"]["double"] and prec["cpu"]["float"]:
        dm = statistics.median(prec["cpu"]["double"])
        fm = statistics.median(prec["cpu"]["float"])
        w(f"| float against double, speed and accuracy | float {fmt_time(fm)} against double {fmt_time(dm)} CPU a "
          f"frame ({100 * (fm / dm - 1):+.1f} %); accuracy: see [Float against double](#float-against-double) | yes |")
    else:
        w("| float against double, speed and accuracy | not measured (no float build ran) | no |")
    curve_rows = os.path.join(d, "curve", "rows.txt")
    if os.path.exists(curve_rows):
        with open(curve_rows) as f:
            settings = sum(1 for _ in f)
        w(f"| the accuracy/speed curve of K, window, iterations | the standard suite evaluated at {settings} "
          "settings, one parameter at a time: see [Accuracy against speed](#accuracy-against-speed) | yes |")
    else:
        w("| the accuracy/speed curve of K, window, iterations | the time curves are below; the evaluation "
          "at other settings did not run (no standard suite) | partly |")
    w("")
    m1 = bench.seconds("BM_MachineTwoJobs/1/real_time", "real")
    m2 = bench.seconds("BM_MachineTwoJobs/2/real_time", "real")
    control = (f" Two jobs of pure arithmetic gained {statistics.median([a / b for a, b in zip(m1, m2)]):.2f}x "
               "from two threads in the same run (the control, `BM_MachineTwoJobs`)." if m1 and m2 else "")
    w("Note on the parallel figure: the two cores are shared; with other processes runnable (see the load "
      "average), the second thread waits for a core, so the speedup measured here is a lower bound." + control)
    w("")

    # --- Tables of every benchmark ---
    w("## Every benchmark")
    w("")
    w("Times per unit of work, CPU and wall, median [min to max] over the repetitions.")
    w("")
    w("| benchmark | unit | CPU | wall | counters |")
    w("|---|---|---|---|---|")

    def row(name, unit, counter=None, extra=""):
        if not bench.has(name):
            w(f"| {name} | {unit} | not run | | |")
            return
        w(f"| {name} | {unit} | {fmt_spread(bench.seconds(name, 'cpu', counter))} | "
          f"{fmt_spread(bench.seconds(name, 'real', counter))} | {extra} |")

    for k in (32, 64, 96):
        row(f"BM_ContourThreeCameras/{k}", f"contour + Jacobians, 3 cameras, K = {k}")
    row("BM_ProjectWithJacobian", "one projection with its 2x3 Jacobian")
    row("BM_LimbPointsWithJacobians", "limb points with their Jacobians")
    if bench.has("BM_MoccdFit"):
        fits = bench.counter("BM_MoccdFit", "fits")
        iters = bench.counter("BM_MoccdFit", "iterations") / fits
        px = bench.counter("BM_MoccdFit", "pixels") / fits
        row("BM_MoccdFit", "one MOCCD fit, default settings", "fits",
            f"{iters:.1f} iterations a fit, {px:.0f} window pixels a fit")
    for n in (1, 2, 4):
        name = f"BM_MoccdFitIterations/{n}"  # the spread shows the disturbed repetitions
        if bench.has(name):
            fits = bench.counter(name, "fits")
            row(name, f"fit with exactly {n} iteration(s)", "fits",
                f"{bench.counter(name, 'pixels') / fits:.0f} pixels a fit")
    for filters, bank in ((1, "{cv}"), (2, "{ca, cv}"), (3, "{ca, cv, cp}")):
        name = f"BM_TrackerFrame/{filters}"
        if bench.has(name):
            row(name, f"tracker frame, {filters} filter(s) {bank}", "frames",
                f"{bench.counter(name, 'iterations_per_fit'):.1f} iterations a fit, "
                f"{100 * bench.counter(name, 'tracking_share'):.0f} % of frames tracking")
    row("BM_ParticleFilterFrame/iterations:6", "reference pf frame (10000 particles, 1 thread)")
    row("BM_ActiveContourFrame/iterations:20", "reference ac frame ({ca, cv, cp})")
    row("BM_FileHalReadFrameSet", "file HAL: acquire + release one set of 3 PGM images")
    row("BM_CameraScreen/0", "camera screen (the daemon, every set): the sequence's 3 images")
    row("BM_CameraScreen/1", "camera screen, worst case: 3 noise images (every tile read, no camera kept)")
    w("")

    # --- Cost against work ---
    w("## Cost against work")
    w("")
    w("MOCCD fits with exactly 4 iterations (5 evaluations) and, except in the window series, a fixed window "
      "of h = 10 (21 pixels a normal), so the work of a fit is known exactly: the window pixels = the sum over "
      "the evaluations of 2 h + 1 for every valid sample point (the pixels every loop of the evaluation "
      "visits; those outside the image or beyond the limb's far side are visited and skipped). The pixels are counted outside the MOCCD by "
      "replaying its iterates (`src/tools/moccd-bench/fit_work.cpp`). Each series is fitted with "
      "time = a + b pixels; b is the time per pixel of an evaluation, a the fixed cost of a fit.")
    w("")
    moccd_runs = [n for n in bench.runs if n.startswith("BM_Moccd")]
    mismatches = sum(bench.counter(n, "replay_mismatches") or 0 for n in moccd_runs)
    counted = sum(bench.counter(n, "fits") or 0 for n in moccd_runs)
    unusable = [n for n in moccd_runs if (bench.counter(n, "usable_share") or 0) < 1]
    w(f"Check of the count: in {mismatches:.0f} of the {counted:.0f} fits of the MOCCD benchmarks the "
      "replay did not end where the fit did (0 means the pixels were counted on the fit's own iterates); "
      + (f"fits that failed in the timed loop: {', '.join(unusable)}." if unusable
         else "every timed fit was usable, as in the replay."))
    w("")
    series = [
        ("sample points K per camera", "BM_MoccdScaleSamples", (24, 48, 72, 96), "samples_per_camera"),
        ("window (pixels per normal)", "BM_MoccdScaleWindow", (5, 10, 20, 40), "pixels_per_normal"),
        ("cameras", "BM_MoccdScaleCameras", (1, 2, 3), "cameras"),
    ]
    for title, family, args_, key in series:
        xs, ys = [], []
        w(f"### {title}")
        w("")
        w(f"| {key} | pixels a fit | CPU a fit | ns a pixel |")
        w("|---|---|---|---|")
        for a in args_:
            name = f"{family}/{a}"
            if not bench.has(name):
                continue
            fits = bench.counter(name, "fits")
            px = bench.counter(name, "pixels") / fits
            t = bench.seconds(name, "cpu", "fits")
            xs.append(px)
            ys.append(statistics.median(t))
            w(f"| {bench.counter(name, key):g} | {px:.0f} | {fmt_spread(t)} | "
              f"{statistics.median(t) / px * 1e9:.1f} |")
        w("")
        if len(xs) >= 3:
            a, b, r2, worst = linear_fit(xs, ys)
            w(f"Linear fit: {fmt_time(a)} + {b * 1e9:.2f} ns x pixels, R^2 = {r2:.4f}, largest residual "
              f"{100 * worst:.1f} % of the time. {'Linear.' if r2 > 0.99 else 'Not linear within 1 % of variance.'}")
            if r2 <= 0.99 and ys[-1] / xs[-1] < ys[0] / xs[0]:
                w("The time a pixel falls as the series grows: a growing share of the window pixels is "
                  "skipped (outside the image, or beyond the limb's far side: "
                  "`MoccdParams::inner_reach_of_width`), and a skipped pixel costs less than a used one.")
            w("")

    w("### Tracker frames (three filters, default settings otherwise)")
    w("")
    w("Here the work is not fixed: the number of iterations follows the fit (20 is the cap), and with a "
      "fixed window the fits behave differently. The share of frames in state tracking is a crude "
      "indicator of accuracy on this one sequence.")
    w("")
    w("| setting | CPU a frame | wall a frame | iterations a fit | frames tracking |")
    w("|---|---|---|---|---|")
    for label, family, args_ in (("K = {}", "BM_TrackerFrameSamples", (24, 48, 72, 96)),
                                 ("fixed window h = {}", "BM_TrackerFrameWindow", (5, 10, 20, 40)),
                                 ("{} camera(s)", "BM_TrackerFrameCameras", (1, 2, 3))):
        for a in args_:
            name = f"{family}/{a}"
            if bench.has(name):
                w(f"| {label.format(a)} | {fmt_spread(bench.seconds(name, 'cpu', 'frames'))} | "
                  f"{fmt_spread(bench.seconds(name, 'real', 'frames'))} | "
                  f"{bench.counter(name, 'iterations_per_fit'):.1f} | "
                  f"{100 * bench.counter(name, 'tracking_share'):.0f} % |")
    w("")

    # --- Parallel ---
    w("### The instances on two threads")
    w("")
    w("`Tracker::predict()`, then `measure(i)` for every instance on two threads (the caller and one worker "
      "created before the timed loop, taking instances from a shared counter; no heap per frame), then "
      "`conclude()`. Wall time per frame:")
    w("")
    w("| instances | 1 thread | 2 threads | speedup | CPU of the calling thread, 1 thread | the same, 2 threads |")
    w("|---|---|---|---|---|---|")
    for filters in (3, 2):
        one = bench.seconds(f"BM_TrackerParallel/{filters}/1/real_time", "real", "frames")
        two = bench.seconds(f"BM_TrackerParallel/{filters}/2/real_time", "real", "frames")
        one_cpu = bench.seconds(f"BM_TrackerParallel/{filters}/1/real_time", "cpu", "frames")
        two_cpu = bench.seconds(f"BM_TrackerParallel/{filters}/2/real_time", "cpu", "frames")
        if one and two:
            w(f"| {filters} | {fmt_spread(one)} | {fmt_spread(two)} | "
              f"{fmt_spread(par[filters], lambda x: f'{x:.2f}x')} | {fmt_spread(one_cpu)} | {fmt_spread(two_cpu)} |")
    w("")
    m1 = bench.seconds("BM_MachineTwoJobs/1/real_time", "real")
    m2 = bench.seconds("BM_MachineTwoJobs/2/real_time", "real")
    if m1 and m2:
        w(f"Control, two jobs of pure arithmetic that share nothing (`BM_MachineTwoJobs`): "
          f"{fmt_spread(m1)} on one thread, {fmt_spread(m2)} on two, a speedup of "
          f"{fmt_spread([a / b for a, b in zip(m1, m2)], lambda x: f'{x:.2f}x')} (2.0x on two free cores). "
          "This is what the machine gave two threads during the run; the instances' speedup can only be "
          "judged against it.")
        w("")
    w("The calling thread's CPU time shows how the work was split: when it falls with two threads while "
      "the wall time does not, the worker did its share but did not get the second core for it (other "
      "processes held it; see the load average), and the speedup says nothing about the code.")
    w("")

    # --- Long run ---
    w("## Long run")
    w("")
    if long_run:
        w(f"`moccd-bench-frames`: {long_run.get('frames')} frames of the three-filter tracker, the sequence "
          "replayed in a loop through the file HAL (the limb jumps back at every wrap, so the loss and "
          "re-initialisation path is part of the run); only `Tracker::step` timed.")
        w("")
        w("| clock | median | p10 | p90 | p99 | max | frames over 3x median | worst frame |")
        w("|---|---|---|---|---|---|---|---|")
        for clock in ("wall", "cpu"):
            g = lambda k: long_run.get(f"{clock}_{k}", "?")
            w(f"| {clock} | {g('median_ms')} ms | {g('p10_ms')} ms | {g('p90_ms')} ms | {g('p99_ms')} ms | "
              f"{g('max_ms')} ms | {g('frames_over_3x_median')} | frame {g('worst_frame_index')}, "
              f"{g('worst_frame_iterations')} iterations, {g('worst_frame_state')} |")
        w("")
        w(f"MOCCD iterations a frame (all instances): {long_run.get('iterations_per_frame')}; share of frames "
          f"tracking: {long_run.get('tracking_share')}.")
    else:
        w("Not run.")
    w("")

    # --- Instruction counts ---
    w("## Instruction counts (callgrind)")
    w("")
    frames_cg = int(meta.get("callgrind_frames", "0") or 0)
    w(f"`valgrind --tool=callgrind --toggle-collect='moccd::Tracker::step*'` on `moccd-bench-frames`, "
      f"all {frames_cg} frames of the sequence once from the coarse initial pose: instructions executed "
      "inside `Tracker::step` only (repeatable, unlike seconds).")
    w("")
    w("aarch64: the cross build of the same loop under `qemu-aarch64 -plugin` with "
      "`scripts/qemu-insn-count.c` (qemu has no callgrind), which counts the whole process; each run is "
      "repeated with `--no-track` and the difference is the tracker's.")
    w("")
    w("| filters | x86-64 instructions a frame | aarch64 instructions a frame | aarch64 / x86-64 | "
      "MOCCD iterations a frame | x86-64 instructions an iteration |")
    w("|---|---|---|---|---|---|")
    ir = {}
    ir_a64 = {}
    for filters in (1, 2, 3):
        total = callgrind_total(os.path.join(d, f"callgrind.{filters}.out"))
        info = read_keys(os.path.join(d, f"callgrind.{filters}.txt"))
        a_run = read_keys(os.path.join(d, f"aarch64.{filters}.txt"))
        a_base = read_keys(os.path.join(d, f"aarch64.{filters}.baseline.txt"))
        if "guest_instructions" in a_run and "guest_instructions" in a_base and frames_cg:
            ir_a64[filters] = (int(a_run["guest_instructions"]) - int(a_base["guest_instructions"])) / frames_cg
        if total is None or not frames_cg:
            w(f"| {filters} | not measured | | | | |")
            continue
        ir[filters] = total / frames_cg
        its = float(info.get("iterations_per_frame", "0") or 0)
        a_text = f"{ir_a64[filters] / 1e6:.1f} million" if filters in ir_a64 else "not measured"
        ratio = f"{ir_a64[filters] / ir[filters]:.2f}" if filters in ir_a64 else ""
        w(f"| {filters} | {ir[filters] / 1e6:.1f} million | {a_text} | {ratio} | {its:.1f} | "
          f"{(ir[filters] / its / 1e6) if its else float('nan'):.2f} million |")
    w("")
    top = callgrind_functions(os.path.join(d, "callgrind.3.annotate.txt"), 8)
    if top:
        w("Where the instructions go (three filters, self cost):")
        w("")
        w("| share | function |")
        w("|---|---|")
        for count, share, name in top:
            w(f"| {share:.1f} % | `{short_name(name)}` |")
        w("")
    host_info = read_keys(os.path.join(d, "callgrind.3.txt"))
    w(f"aarch64 under qemu: {meta.get('aarch64_status', 'not attempted')}. The counts are exact for the "
      "build, but say nothing about the board's speed by themselves: see the budget below.")
    if aarch64:
        same_work = (aarch64.get("iterations_per_frame") == host_info.get("iterations_per_frame") and
                     aarch64.get("tracking_share") == host_info.get("tracking_share"))
        a_sum, h_sum = aarch64.get("phi_checksum"), host_info.get("phi_checksum")
        if a_sum and h_sum:
            diff = abs(float(a_sum) - float(h_sum)) / max(abs(float(h_sum)), 1e-300)
            poses = "bit for bit the same poses" if a_sum == h_sum else f"poses whose checksum differs by {diff:.1e} (relative)"
        else:
            poses = "no pose checksum"
        w(f"Under qemu the aarch64 build tracked the same {frames_cg} frames with "
          f"{aarch64.get('iterations_per_frame')} iterations a frame and a tracking share of "
          f"{aarch64.get('tracking_share')} (host: {host_info.get('iterations_per_frame')} and "
          f"{host_info.get('tracking_share')}; {'the same work' if same_work else 'different work'}), "
          f"and {poses} (sum of phi over the frames: aarch64 {a_sum}, host {h_sum}).")
    w("")

    # --- Memory ---
    w("## Float against double")
    w("")
    if prec and prec["cpu"]["double"] and prec["cpu"]["float"]:
        float_default = "MOCCD_PIXEL_FLOAT" in flags
        w("The MOCCD's per-pixel arithmetic (the bilinear samples, the weights and moments of the local "
          "statistics, the normal sums) in float (`PixelReal`, a build with `-DMOCCD_PIXEL_FLOAT=ON`, in "
          "`build/bench-float`) against double (the host preset). Positions along the normals and "
          "everything per sample point stay double in both. Speed: `moccd-bench-frames --frames 300 "
          "--filters 3` of the two builds, alternated three times, and callgrind as above.")
        w("")
        w("| | double | float | float / double |")
        w("|---|---|---|---|")
        dcpu, fcpu = prec["cpu"]["double"], prec["cpu"]["float"]
        dm, fm = statistics.median(dcpu), statistics.median(fcpu)
        w(f"| CPU a frame, median of the frame loop, over 3 runs | {fmt_spread(dcpu)} | {fmt_spread(fcpu)} "
          f"| {fm / dm:.3f} |")
        ir_d = callgrind_total(os.path.join(d, "callgrind.3.out"))
        if ir_d and prec["ir_float"] and frames_cg:
            w(f"| instructions a frame (callgrind, {frames_cg} frames) | {ir_d / frames_cg / 1e6:.2f} million | "
              f"{prec['ir_float'] / frames_cg / 1e6:.2f} million | {prec['ir_float'] / ir_d:.3f} |")
        di, fi = prec["info"].get("double", {}), prec["info"].get("float", {})
        w(f"| MOCCD iterations a frame, share of frames tracking | {di.get('iterations_per_frame', '?')}, "
          f"{di.get('tracking_share', '?')} | {fi.get('iterations_per_frame', '?')}, {fi.get('tracking_share', '?')} | |")
        ev = prec["eval"]
        if "double" in ev and "float" in ev:
            de, fe = ev["double"], ev["float"]
            w(f"| recognition rate, standard suite ({prec['suite'].get('suite_sequences', '?')} sequences, "
              f"`moccd-eval`) | {100 * de['recognition_rate']:.1f} % | {100 * fe['recognition_rate']:.1f} % | |")
            w(f"| lost frames of {de.get('frames', '?')} | {de['lost_frames']} | {fe['lost_frames']} | |")
            dp, fp = mean_point_errors(de), mean_point_errors(fe)
            for point in dp:
                if point in fp:
                    w(f"| mean error of {point}, mean over the sequences | {100 * dp[point]:.2f} cm | "
                      f"{100 * fp[point]:.2f} cm | |")
        else:
            w(f"| standard suite | not evaluated: no complete sequence in `{prec['suite'].get('suite', '?')}` "
              "(scripts/make-benchmark.sh, or --suite DIR) | | |")
        w("")
        rows_d, rows_f = prec["rows"]["double"], prec["rows"]["float"]
        n = min(len(rows_d), len(rows_f))
        if n:
            groups = (("position p1 (m)", range(0, 3)), ("angles (rad)", range(3, 7)), ("radii (m)", range(7, 9)))
            same_state = sum(1 for a, b in zip(rows_d, rows_f) if a["state"] == b["state"])
            first_diff = next((i for i, (a, b) in enumerate(zip(rows_d, rows_f))
                               if any(a[f"phi_{k}"] != b[f"phi_{k}"] for k in range(9))), None)
            parts = []
            for label, ks in groups:
                diffs = [max(abs(float(a[f"phi_{k}"]) - float(b[f"phi_{k}"])) for k in ks)
                         for a, b in zip(rows_d[:n], rows_f[:n])]
                parts.append(f"{label}: median {statistics.median(diffs):.2g}, largest {max(diffs):.2g}")
            w(f"The reported phi of the two builds, frame by frame over the {n} frames of the run above "
              f"(the three-filter tracker on `{meta.get('sequence', '?')}`, replayed in a loop): {'; '.join(parts)}. "
              f"Same state in {same_state} of {n} frames; "
              + (f"the first frame that differs at all is frame {first_diff}." if first_diff is not None
                 else "no frame differs.")
              + " The tracker feeds each frame's fit into the next frame's prior, so a difference, once "
              "there, is carried along the sequence.")
            w("")
        w(f"Built by default: {'float' if float_default else 'double'} (`MOCCD_PIXEL_FLOAT` "
          f"{'ON' if float_default else 'OFF'}). Float pays only if it is faster and the accuracy is unchanged "
          "within what these runs can show: here float takes "
          f"{100 * (fm / dm - 1):+.1f} % of CPU time"
          + (f" and {100 * (prec['ir_float'] / ir_d - 1):+.1f} % of instructions" if ir_d and prec["ir_float"] else "")
          + ". The pixel loops are scalar in both builds (no -march, no fast-math, so the compiler "
          "neither vectorises the sums over the pixels nor reorders them), where a float operation costs "
          "what a double one does; float saves some conversions of the float profile and adds others (the "
          "table lookups and the side statistics stay double).")
        if "double" in ev and "float" in ev:
            de, fe = ev["double"], ev["float"]
            same = (de["recognition_rate"] == fe["recognition_rate"] and de["lost_frames"] == fe["lost_frames"])
            w("")
            w(f"Accuracy on the standard suite: recognition {100 * de['recognition_rate']:.1f} % (double) against "
              f"{100 * fe['recognition_rate']:.1f} % (float), lost frames {de['lost_frames']} against "
              f"{fe['lost_frames']}: " + ("the same." if same else
              "not the same. The two builds differ only in the rounding of the pixel arithmetic, so this is the spread that rounding "
              "alone gives the suite's figures, not an accuracy of float or of double: it bounds what any "
              "comparison of the two can show on this suite."))
        faster = fm < min(dcpu)
        w("")
        w("Decision: " + ("float is faster than every run of double here; check the accuracy above before "
                          "switching the default." if faster else
                          "double stays: float is not faster (its median is not below the fastest run of "
                          "double), so nothing pays for its rounding."))
    else:
        w("Not measured: the float build did not run (see scripts/bench.sh).")
    w("")
    curve = os.path.join(d, "curve", "section.md")
    if os.path.exists(curve):
        with open(curve) as f:  # written by scripts/bench-curve.py from the runs of bench-curve.sh
            L.extend(f.read().rstrip("\n").split("\n"))
    else:
        w("## Accuracy against speed")
        w("")
        w("Not measured: scripts/bench-curve.sh did not run.")
    w("")
    w("## Working memory")
    w("")
    st = int(ctx.get("sizeof_tracker", "0"))
    sm = int(ctx.get("sizeof_moccd", "0"))
    w("| what | bytes | note |")
    w("|---|---|---|")
    w(f"| `sizeof(Tracker)` | {st} ({st / 1024:.0f} KiB) | everything the tracker holds, inline: "
      f"3 MOCCD instances, 3 filters, the rig, the configuration |")
    w(f"| of which `sizeof(Moccd)` x 3 | {3 * sm} ({3 * sm / 1024:.0f} KiB) | per instance {sm} bytes "
      "(grey-value profiles, contours with 2x9 Jacobians and statistics of every camera, sized by "
      "`capacity.hpp`) |")
    w(f"| `sizeof(GaussianTable)` | {ctx.get('sizeof_gaussian_table', '?')} | one static table shared by "
      "all instances, built before main() |")
    fp = int(ctx.get("frame_pool_bytes_this_sequence", "0"))
    fc = int(ctx.get("frame_pool_capacity_bytes", "0"))
    w(f"| file HAL frame pool, this sequence | {fp} ({fp / 2 ** 20:.1f} MiB) | kFramePoolSlots slots of "
      "every camera's image at this sequence's resolution, 2 bytes a sample, allocated in start() |")
    w(f"| frame pool at the capacity | {fc} ({fc / 2 ** 20:.0f} MiB) | kFramePoolSlots x kMaxCameras x "
      "kMaxImagePixels x 2 bytes (`capacity.hpp`) |")
    w(f"| `sizeof(hal::FileCapture)` | {ctx.get('sizeof_file_capture', '?')} | the HAL object without its "
      "pool and its timestamp table |")
    w("")

    # --- Board budget ---
    w("## Budget on a Cortex-A72 board (an estimate)")
    w("")
    if 3 in ir and med:
        ipns = ir[3] / med[0] / 1e9
        measured_a64 = 3 in ir_a64
        a64 = ir_a64[3] if measured_a64 else ir[3]
        more = 1.0 if measured_a64 else 1.3  # the unmeasured aarch64/x86-64 ratio, at its worst
        lo_t = a64 / (1.5 * 1.5e9)
        hi_t = a64 * more / (0.8 * 1.5e9)
        w(f"Measured here: {ir[3] / 1e6:.0f} million x86-64 instructions a frame (three filters) in "
          f"{fmt_time(med[0])} of CPU, {ipns:.1f} instructions a nanosecond ({ipns * 1e3 / float(ctx.get('mhz_per_cpu', 1)):.1f} "
          f"a cycle at the reported {ctx.get('mhz_per_cpu', '?')} MHz), so scaling seconds by the ratio of the "
          "clocks would flatter the board. The "
          "estimate therefore starts from the instruction count and assumes:")
        w("")
        if measured_a64:
            w(f"- the aarch64 build's {a64 / 1e6:.0f} million instructions a frame, as counted under qemu "
              "above (measured; the board runs the same binary);")
        else:
            w("- the aarch64 build executes 1.0 to 1.3 times as many instructions as x86-64 (not measured: "
              "the aarch64 count did not run);")
        w("- a Cortex-A72 sustains 0.8 to 1.5 instructions a cycle on this scalar double-precision code "
          "(an assumption for its 3-wide out-of-order core, not a measurement);")
        w("- 1.5 GHz (Raspberry Pi 4 class).")
        w("")
        w(f"That gives {fmt_time(lo_t)} to {fmt_time(hi_t)} a frame on one core: "
          f"{1 / hi_t:.0f} to {1 / lo_t:.0f} frames a second. A 30 frames-per-second head leaves 33 ms a "
          f"frame, so one core {'keeps up' if hi_t < 33e-3 else ('keeps up only at the optimistic end' if lo_t < 33e-3 else 'does not keep up')}"
          " at the current settings. With the three instances on three of the board's four cores the MOCCD "
          "part divides by up to three (the instances are independent; their fits are most of the "
          f"instructions, see the profile): about {fmt_time(lo_t / 3)} to {fmt_time(hi_t / 3)} a frame, "
          "if the board's cores scale as they should (not measured here: this host has two shared cores).")
        w("")
        w("These are estimates to plan with, not measurements: `moccd-bench-frames` on the board gives the "
          "real figures.")
    else:
        w("Not computed: the instruction count or the frame time is missing.")
    w("")
    w("## What costs the time")
    w("")
    if top and bench.has("BM_MoccdFit"):
        pixel_loops = sum(share for _, share, name in top
                          if re.search(r"sample_normals|sample_inside|window_weights|local_statistics|accumulate|confirmation", name))
        geometry = sum(share for _, share, name in top if re.search(r"Akima|Contour|Dual|limb|project", name))
        fits = bench.counter("BM_MoccdFit", "fits")
        iters = bench.counter("BM_MoccdFit", "iterations") / fits
        w(f"The pixel loops of the MOCCD (sampling the normals, their window weights, the local statistics, the normal equations, "
          f"the confirmation) take {pixel_loops:.0f} % of the instructions of a frame; the contour with its "
          f"dual-number Jacobians {geometry:.0f} % (of the functions listed above). A default fit runs "
          f"{iters:.1f} iterations here (cap: max_iterations = {ctx.get('moccd_max_iterations', '?')}), and "
          "each iteration evaluates every camera's windows anew, so the frame time is the iteration count "
          "times the instances times the pixels of an evaluation: fewer iterations (a fit that converges), "
          "fewer or cheaper pixels (window, K) or the instances in parallel are the levers.")
    else:
        w("Not computed: the profile or the fit benchmark is missing.")
    w("")
    with open(args.out, "w") as f:
        f.write("\n".join(L))


if __name__ == "__main__":
    main()
