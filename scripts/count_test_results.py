#!/usr/bin/python3
"""Counts the test cases in a catkin test_results folder and prints 'N passed, N failed'.

Used by run_tests.sh, and imported by run_sanitizers.sh which adds its own failures.
rostest writes its summary (rostest-test_ros_X.xml) and the test node's own cases
(rosunit-X.xml); the cases are counted once, the summary only if the node left no cases.
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET


def count(results_dir):
    """(test cases, failed cases) under results_dir; printing each failing file."""
    tests = failed = 0
    paths = sorted(glob.glob(results_dir + "/**/*.xml", recursive=True))
    names = {os.path.basename(p) for p in paths}

    def counted(path):
        base = os.path.basename(path)
        if base.startswith("rostest-test_ros_"):
            return "rosunit-" + base[len("rostest-test_ros_"):] not in names
        return True

    for path in filter(counted, paths):
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError:
            print(f"unreadable result file {path}")
            failed += 1
            continue
        for suite in [root] if root.tag == "testsuite" else root.findall("testsuite"):
            n = int(suite.get("tests", 0))
            f = int(suite.get("failures", 0)) + int(suite.get("errors", 0))
            tests += n
            failed += f
            if f:
                print(f"FAILED in {path}: {f} of {n}")
    if tests == 0:
        print("no test results found")
        failed += 1
    return tests, failed


def summary(tests, failed):
    return f"{max(tests - failed, 0)} passed, {failed} failed"


if __name__ == "__main__":
    tests, failed = count(sys.argv[1])
    print(summary(tests, failed))
    sys.exit(1 if failed else 0)
