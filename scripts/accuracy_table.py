#!/usr/bin/python3
"""One table from the per-run reports of scripts/evaluate_accuracy.sh.

    accuracy_table.py [--check none|issue4|loose] [--first-seed S --seeds N] OUT_DIR SCENARIO...

Reads OUT_DIR/SCENARIO/seed*.report (landing_bag_eval's report; the key=value lines after
"# key=value") and OUT_DIR/SCENARIO/seed*.status, and prints per scenario and band (500, 100,
10 m, as defined by the report): the worst max position error over the seeds, the RMS over all
seeds' frames, the RMS Cramer-Rao bound and the ratio RMS/bound (over the frames that carry a
bound), the worst max |yaw| error and the minimum 3-sigma fraction; per scenario the worst
convergence time and the 3-sigma fraction over all tracked frames. Issue 4's targets stand beside
each number; a missed one is marked FAIL. --check exits 1 when the named set of targets is missed
(issue4, or the loose regression bars below) or a run is missing or crashed.
"""
import argparse
import glob
import math
import os
import re
import sys

BANDS = ("500", "100", "10")
# Issue 4: max position [m], max |yaw| [deg] per band; convergence [s]; 3-sigma fraction.
ISSUE4 = {
    "position": {"500": 2.0, "100": 0.75, "10": 0.10},
    "yaw": {"500": 2.5, "100": 0.75, "10": 0.10},
    "convergence_s": 5.0,
    "three_sigma": 0.95,
}
# Loose regression bars for the CI's reduced run (ci_short, 3 seeds; no frames at 500 m): about
# 5x what the estimator reaches today (0.08 / 0.07 m, 0.03 / 0.02 deg, 2.4 s from the beacons
# becoming detectable, 100% per band within 3 sigma), so only a real regression trips them.
LOOSE = {
    "position": {"500": 5.0, "100": 0.5, "10": 0.3},
    "yaw": {"500": 2.5, "100": 0.5, "10": 0.3},
    "convergence_s": 10.0,
    "three_sigma": 0.80,
}


def read_report(path):
    values = {}
    with open(path) as f:
        in_keys = False
        for line in f:
            line = line.strip()
            if line == "# key=value":
                in_keys = True
                continue
            if in_keys and "=" in line:
                key, value = line.split("=", 1)
                values[key] = value
    return values


def number(values, key):
    try:
        return float(values[key])
    except (KeyError, ValueError):
        return None


def worst_axis_fraction(values, prefix):
    """The smallest of the x, y and z fractions within 3 sigma (issue 4 asks it of each axis)."""
    fractions = [number(values, prefix + axis) for axis in ("x", "y", "z")]
    return None if None in fractions else min(fractions)


def seed_of(path):
    m = re.search(r"seed(\d+)\.", os.path.basename(path))
    return int(m.group(1)) if m else -1


class Runs:
    """The runs of one scenario."""

    def __init__(self, directory, expected_seeds):
        self.reports = {}
        self.problems = []
        statuses = {seed_of(p): open(p).read().strip() for p in glob.glob(os.path.join(directory, "seed*.status"))}
        seeds = sorted(set(expected_seeds) if expected_seeds else set(statuses) | {
            seed_of(p) for p in glob.glob(os.path.join(directory, "seed*.report"))})
        for seed in seeds:
            status = statuses.get(seed, "missing")
            report = os.path.join(directory, "seed%d.report" % seed)
            if status != "ok" or not os.path.exists(report):
                self.problems.append("seed %d: %s" % (seed, status if status != "ok" else "no report"))
                continue
            values = read_report(report)
            if values.get("truth") != "yes" or "frames.scored" not in values:
                self.problems.append("seed %d: report without truth" % seed)
                continue
            self.reports[seed] = values

    def band(self, band):
        """Aggregates of one band over the seeds."""
        agg = {"seeds": 0, "frames": 0, "max_pos": None, "max_yaw": None, "three_sigma_min": None,
               "sq": 0.0, "bound_frames": 0, "bound_sq": 0.0, "err_bound_sq": 0.0, "worst_seed": None,
               "seeds_ok": 0}
        for seed, v in self.reports.items():
            p = "band.%s." % band
            frames = int(number(v, p + "frames") or 0)
            if frames == 0:
                continue
            agg["seeds"] += 1
            agg["frames"] += frames
            max_pos = number(v, p + "max_position_m")
            if max_pos <= ISSUE4["position"][band]:
                agg["seeds_ok"] += 1
            if agg["max_pos"] is None or max_pos > agg["max_pos"]:
                agg["max_pos"], agg["worst_seed"] = max_pos, seed
            yaw = number(v, p + "max_abs_yaw_deg")
            agg["max_yaw"] = yaw if agg["max_yaw"] is None else max(agg["max_yaw"], yaw)
            agg["sq"] += frames * number(v, p + "rms_position_m") ** 2
            bound_frames = int(number(v, p + "bound_frames") or 0)
            if bound_frames > 0:
                agg["bound_frames"] += bound_frames
                agg["bound_sq"] += bound_frames * number(v, p + "rms_bound_m") ** 2
                err = number(v, p + "rms_position_bound_frames_m")
                if err is not None:
                    agg["err_bound_sq"] += bound_frames * err ** 2
            sigma = worst_axis_fraction(v, p + "within_3sigma.")
            if sigma is not None:
                agg["three_sigma_min"] = sigma if agg["three_sigma_min"] is None else min(agg["three_sigma_min"], sigma)
        agg["rms"] = math.sqrt(agg["sq"] / agg["frames"]) if agg["frames"] else None
        if agg["bound_frames"]:
            agg["bound"] = math.sqrt(agg["bound_sq"] / agg["bound_frames"])
            agg["ratio"] = math.sqrt(agg["err_bound_sq"] / agg["bound_frames"]) / agg["bound"] if agg["bound"] > 0 else None
        else:
            agg["bound"] = agg["ratio"] = None
        return agg

    def overall(self):
        converged = [number(v, "convergence.time_s") if v.get("converged") == "1" else None
                     for v in self.reports.values()]
        sigma = [worst_axis_fraction(v, "within_3sigma.") for v in self.reports.values()]
        sigma = [s for s in sigma if s is not None]
        return {
            "runs": len(self.reports),
            "converged": sum(1 for c in converged if c is not None),
            "worst_convergence": None if (None in converged or not converged) else max(converged),
            "three_sigma_min": min(sigma) if sigma else None,
            "max_pos": max((number(v, "position.max_m") for v in self.reports.values()), default=None),
            "max_yaw": max((number(v, "yaw.max_deg") for v in self.reports.values()), default=None),
            "lost": sum(int(number(v, "lost_episodes") or 0) for v in self.reports.values()),
        }


def fmt(x, pattern="%.3f"):
    return "-" if x is None else pattern % x


def verdict(value, target, lower_is_better=True):
    if value is None:
        return "  n/a"
    ok = value <= target if lower_is_better else value >= target
    return "   ok" if ok else " FAIL"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out_dir")
    parser.add_argument("scenarios", nargs="+")
    parser.add_argument("--check", choices=("none", "issue4", "loose"), default="none")
    parser.add_argument("--first-seed", type=int, default=None)
    parser.add_argument("--seeds", type=int, default=None)
    args = parser.parse_args()
    expected = None
    if args.first_seed is not None and args.seeds is not None:
        expected = list(range(args.first_seed, args.first_seed + args.seeds))
    checked = {"issue4": ISSUE4, "loose": LOOSE}.get(args.check)

    issue_failures = 0
    check_failures = []
    problems = []
    header = ("%-13s %5s %5s %6s | %8s %8s %5s %5s | %7s %7s %7s | %8s %6s %5s | %7s %5s %5s"
              % ("scenario", "band", "seeds", "frames", "max [m]", "target", "", "okseeds", "RMS [m]", "CRLB [m]", "RMS/CR",
                 "max|yaw|", "target", "", "3s min", "tgt", ""))
    print("Accuracy over seeds (worst max over seeds; RMS over all seeds' frames; CRLB = RMS Cramer-Rao bound;")
    print("okseeds = seeds whose max position error meets the target; yaw in deg; 3s min = minimum over seeds")
    print("and over the x, y, z axes of the fraction of the band's tracked frames within 3 sigma on that axis;")
    print("convergence: error below 5 m for good, timed from the first frame with 4 beacons detected near")
    print("their true projection)")
    print(header)
    print("-" * len(header))
    for name in args.scenarios:
        runs = Runs(os.path.join(args.out_dir, name), expected)
        problems += ["%s %s" % (name, p) for p in runs.problems]
        for band in BANDS:
            a = runs.band(band)
            if a["frames"] == 0:
                print("%-13s %5s %5d %6d   (no frames in this band)" % (name, band, 0, 0))
                continue
            pos_v = verdict(a["max_pos"], ISSUE4["position"][band])
            yaw_v = verdict(a["max_yaw"], ISSUE4["yaw"][band])
            sig_v = verdict(a["three_sigma_min"], ISSUE4["three_sigma"], lower_is_better=False)
            issue_failures += [pos_v, yaw_v, sig_v].count(" FAIL")
            print("%-13s %5s %5d %6d | %8s %8.2f %5s %7s | %7s %7s %7s | %8s %6.2f %5s | %6s%% %4.0f%% %5s"
                  % (name, band, a["seeds"], a["frames"], fmt(a["max_pos"]), ISSUE4["position"][band], pos_v,
                     "%d/%d" % (a["seeds_ok"], a["seeds"]),
                     fmt(a["rms"]), fmt(a["bound"]), fmt(a["ratio"], "%.1f"), fmt(a["max_yaw"]),
                     ISSUE4["yaw"][band], yaw_v, fmt(None if a["three_sigma_min"] is None else 100 * a["three_sigma_min"], "%.1f"),
                     100 * ISSUE4["three_sigma"], sig_v))
            if checked:
                if a["max_pos"] is None or a["max_pos"] > checked["position"][band]:
                    check_failures.append("%s band %s: max position %s m > %g m" % (name, band, fmt(a["max_pos"]), checked["position"][band]))
                if a["max_yaw"] is None or a["max_yaw"] > checked["yaw"][band]:
                    check_failures.append("%s band %s: max |yaw| %s deg > %g deg" % (name, band, fmt(a["max_yaw"]), checked["yaw"][band]))
                if a["three_sigma_min"] is None or a["three_sigma_min"] < checked["three_sigma"]:
                    check_failures.append("%s band %s: 3-sigma fraction %s < %g" % (name, band, fmt(a["three_sigma_min"]), checked["three_sigma"]))
        o = runs.overall()
        conv_v = verdict(o["worst_convergence"], ISSUE4["convergence_s"]) if o["runs"] else "  n/a"
        if o["runs"] and o["converged"] < o["runs"]:
            conv_v = " FAIL"
        sig_v = verdict(o["three_sigma_min"], ISSUE4["three_sigma"], lower_is_better=False)
        issue_failures += [conv_v, sig_v].count(" FAIL")
        print("%-13s %5s %5d runs | converged %d/%d, worst convergence %s s (target %g s)%s | all frames: max %s m,"
              " max|yaw| %s deg, 3s min %s%%%s, LOST episodes %d"
              % (name, "all", o["runs"], o["converged"], o["runs"], fmt(o["worst_convergence"], "%.2f"),
                 ISSUE4["convergence_s"], conv_v, fmt(o["max_pos"]), fmt(o["max_yaw"]),
                 fmt(None if o["three_sigma_min"] is None else 100 * o["three_sigma_min"], "%.1f"), sig_v, o["lost"]))
        if checked:
            if o["runs"] == 0 or o["converged"] < o["runs"] or o["worst_convergence"] > checked["convergence_s"]:
                check_failures.append("%s: convergence %s s (%d/%d converged), bar %g s" % (
                    name, fmt(o["worst_convergence"], "%.2f"), o["converged"], o["runs"], checked["convergence_s"]))
        print("-" * len(header))
    print("Issue 4 targets: %d FAIL mark%s%s" % (issue_failures, "" if issue_failures == 1 else "s",
                                                " (all met)" if issue_failures == 0 else ""))
    status = 0
    if problems:
        print("Runs without a usable report (counted as failures): " + "; ".join(problems))
        status = 1
    if checked:
        if check_failures:
            print("CHECK %s FAILED:" % args.check)
            for f in check_failures:
                print("  " + f)
            status = 1
        else:
            print("CHECK %s passed" % args.check)
    elif problems:
        status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
