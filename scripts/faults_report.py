#!/usr/bin/python3
"""Per-fault figures of issue 6 from the runs of scripts/evaluate_faults.sh.

    faults_report.py OUT_DIR SCENARIO_DIR NAME...

Reads OUT_DIR/NAME/seed*.report and seed*.csv (landing_bag_eval, via evaluate_accuracy.sh
--keep-csv) and SCENARIO_DIR/NAME.yaml (the fault's intervals). A seed passes when
  (a) it keeps within issue 4's bars (max position and |yaw| error per band, accuracy_table.py), or
  (b) it declared LOST and was TRACKING again within 3 s after the fault ended (faults with
      intervals: the end of the last one; persistent faults: the end of each LOST episode),
and in either case
  (c) it never reported TRACKING with an error beyond 3 sigma (on x, y or z, from the published
      covariance) for more than 1 s in a row.
Prints per fault the seeds meeting (a), (b), (c) and passing, and per seed the figures; exits 1
when a seed of any fault fails or a run is missing.
"""
import csv
import glob
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from accuracy_table import BANDS, ISSUE4, number, read_report  # noqa: E402

EPOCH_S = 1000.0           # the simulator's t = 0 on the message clock (SimulationRun::kEpochS)
REACQUIRE_S = 3.0
OVERCONFIDENT_LIMIT_S = 1.0


def fault_end(scenario_path):
    """End of the last fault interval of the scenario (sim time), None for a persistent fault."""
    text = open(scenario_path).read()
    ends = [float(m.group(1)) for m in re.finditer(r"\[\s*[-\d.]+\s*,\s*([-\d.]+)\s*\]", text)]
    return max(ends) if ends else None


def within_bars(report):
    for band in BANDS:
        p = "band.%s." % band
        if int(number(report, p + "frames") or 0) == 0:
            continue
        if number(report, p + "max_position_m") > ISSUE4["position"][band]:
            return False
        if number(report, p + "max_abs_yaw_deg") > ISSUE4["yaw"][band]:
            return False
    return True


def read_frames(path):
    frames = []
    for row in csv.DictReader(open(path)):
        frame = {"t": float(row["stamp"]) - EPOCH_S, "state": row["state"]}
        try:
            errors = [abs(float(row["err_" + a])) for a in "xyz"]
            sigmas = [math.sqrt(max(float(row["var_" + a]), 0.0)) for a in "xyz"]
            frame["beyond_3sigma"] = any(e > 3.0 * s for e, s in zip(errors, sigmas))
        except (KeyError, ValueError):  # no truth for this frame
            frame["beyond_3sigma"] = False
        frames.append(frame)
    return frames


def lost_episodes(frames):
    """(start, end) of each stretch not TRACKING after the first TRACKING; end None if never again."""
    episodes, start, tracked = [], None, False
    for f in frames:
        if f["state"] == "TRACKING":
            if start is not None:
                episodes.append((start, f["t"]))
                start = None
            tracked = True
        elif tracked and start is None and f["state"] == "LOST":
            start = f["t"]
    if start is not None:
        episodes.append((start, None))
    return episodes


def reacquired(frames, end):
    episodes = lost_episodes(frames)
    if not episodes:
        return False
    if end is None:
        return all(e is not None and e - s <= REACQUIRE_S for s, e in episodes)
    tracking_after = next((f["t"] for f in frames if f["t"] >= end and f["state"] == "TRACKING"), None)
    return tracking_after is not None and tracking_after - end <= REACQUIRE_S


def longest_overconfident(frames):
    """Longest stretch of TRACKING frames beyond 3 sigma, in seconds (frame to next frame)."""
    longest, start = 0.0, None
    for i, f in enumerate(frames):
        bad = f["state"] == "TRACKING" and f["beyond_3sigma"]
        if bad and start is None:
            start = f["t"]
        if start is not None and (not bad or i == len(frames) - 1):
            stop = f["t"] if not bad else f["t"] + (f["t"] - frames[i - 1]["t"] if i else 0.0)
            longest = max(longest, stop - start)
            start = None
    return longest


def main():
    out, scenario_dir, names = sys.argv[1], sys.argv[2], sys.argv[3:]
    failed = 0
    print("%-26s %5s %12s %14s %14s %6s" % ("fault", "seeds", "within bars", "LOST+reacq.", "3-sigma<=1s", "pass"))
    details = []
    for name in names:
        end = fault_end(os.path.join(scenario_dir, name + ".yaml"))
        counts = {"seeds": 0, "bars": 0, "reacquired": 0, "consistent": 0, "pass": 0}
        reports = glob.glob(os.path.join(out, name, "seed*.report"))
        for report_path in sorted(reports, key=lambda p: int(re.search(r"seed(\d+)\.report$", p).group(1))):
            seed = re.search(r"seed(\d+)\.report$", report_path).group(1)
            csv_path = report_path[: -len(".report")] + ".csv"
            counts["seeds"] += 1
            if not os.path.exists(csv_path):
                details.append("  %s seed %s: no CSV" % (name, seed))
                continue
            frames = read_frames(csv_path)
            bars = within_bars(read_report(report_path))
            reacq = reacquired(frames, end)
            overconfident = longest_overconfident(frames)
            consistent = overconfident <= OVERCONFIDENT_LIMIT_S
            ok = (bars or reacq) and consistent
            for key, value in (("bars", bars), ("reacquired", reacq), ("consistent", consistent), ("pass", ok)):
                counts[key] += int(value)
            episodes = ", ".join("%.1f-%s" % (s, "never" if e is None else "%.1f" % e) for s, e in lost_episodes(frames))
            details.append("  %s seed %s: %s, within bars %s, LOST %s, longest TRACKING beyond 3 sigma %.2f s"
                           % (name, seed, "pass" if ok else "FAIL", "yes" if bars else "no", episodes or "never",
                              overconfident))
        expected = len(glob.glob(os.path.join(out, name, "seed*.status")))
        if counts["pass"] < counts["seeds"] or counts["seeds"] < expected or counts["seeds"] == 0:
            failed += 1
        print("%-26s %5d %12d %14d %14d %6d" % (name, counts["seeds"], counts["bars"], counts["reacquired"],
                                               counts["consistent"], counts["pass"]))
    print("fault ends (sim time): " + ", ".join(
        "%s %s" % (n, fault_end(os.path.join(scenario_dir, n + ".yaml")) or "persistent") for n in names))
    print("\n".join(details))
    print("%d passed, %d failed" % (len(names) - failed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
