#!/usr/bin/python3
"""Judges the sanitizer reports of a run (scripts/run_sanitizers.sh): files <prefix>.<exe>.<pid>
written by ASan/UBSan's log_path with log_exe_name=1 (with clang's combined runtime either
sanitizer's log_path may receive any report, so a report is judged by its text).

A report fails the run when it is
- an AddressSanitizer or UBSan error, from any process (it aborted that process), or
- a leak report from one of our processes: an executable named on the command line (ours:
  the package's binaries and the nodelet manager that runs our plugin), or any process whose
  leak passes through our libraries or binaries.
Leak-only reports of any other process that runs with the ASan runtime (a tool started with it
preloaded, such as the self-test's foreign_tool) are not our code: listed, never counted.

    scripts/sanitizer_reports.py REPORT_DIR OUR_EXECUTABLE...
Prints each failing report (first 40 lines) and "sanitizer reports from project processes: N";
exits with N (capped at 100).
"""
import glob
import os
import re
import sys

# A stack frame in one of our libraries or executables (module paths show without debug info).
OUR_CODE = re.compile(r"libbeacon_landing_|/lib/beacon_landing/|beacon_landing::")


def judge(report_dir, ours):
    """(failing report paths, names of processes whose leak reports were ignored)."""
    failing, ignored = [], []
    for path in sorted(glob.glob(os.path.join(report_dir, "*"))):
        exe = os.path.basename(path).partition(".")[2].rsplit(".", 1)[0]
        with open(path, errors="replace") as f:
            text = f.read()
        error = "ERROR: AddressSanitizer" in text or "runtime error:" in text
        if not error and exe not in ours and not OUR_CODE.search(text):
            ignored.append(exe)
            continue
        failing.append(path)
    return failing, ignored


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    failing, ignored = judge(sys.argv[1], set(sys.argv[2:]))
    for path in failing:
        with open(path, errors="replace") as f:
            lines = f.read().splitlines()
        print(f"SANITIZER REPORT {path}:")
        print("\n".join(lines[:40]))
    if ignored:
        print(f"ignored leak reports of {len(ignored)} processes that are not ours: {sorted(set(ignored))}")
    print(f"sanitizer reports from project processes: {len(failing)}")
    sys.exit(min(len(failing), 100))


if __name__ == "__main__":
    main()
