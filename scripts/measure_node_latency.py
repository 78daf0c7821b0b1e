#!/usr/bin/python3
"""Runs the live demo (launch/demo.launch: the simulator at 25 Hz camera, the estimator nodelet)
on a private ROS master and reports the node's latencies from ~status over a window:
stamp_latency_ms (image header.stamp to ~pose publication) and latency_ms (image callback entry
to ~pose publication), median, 90th percentile and max, plus the camera rate seen.

    scripts/measure_node_latency.py [--seconds 30] [--port 11734]
Needs the built workspace sourced (. .ws/devel/setup.bash)."""
import argparse
import os
import signal
import statistics
import subprocess
import sys
import time


def percentile(values, q):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * (len(ordered) - 1) + 0.5))]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=30.0, help="measuring window once frames arrive")
    parser.add_argument("--port", type=int, default=11734, help="private ROS master port")
    args = parser.parse_args()
    os.environ["ROS_MASTER_URI"] = "http://localhost:%d" % args.port
    demo = subprocess.Popen(["roslaunch", "-p", str(args.port), "beacon_landing", "demo.launch"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        import rospy
        from beacon_landing.msg import EstimatorStatus
        deadline = time.time() + 60.0
        while True:
            try:
                rospy.init_node("measure_node_latency", anonymous=True, disable_signals=True)
                break
            except Exception:  # the master is not up yet
                if time.time() > deadline:
                    raise
                time.sleep(1.0)
        samples = []
        rospy.Subscriber("/landing_estimator/status", EstimatorStatus, samples.append, queue_size=100)
        while not samples and time.time() < deadline:
            time.sleep(0.2)
        if not samples:
            sys.exit("no ~status within 60 s")
        del samples[:]
        start = time.time()
        time.sleep(args.seconds)
        window = list(samples)
        elapsed = time.time() - start
    finally:
        os.killpg(demo.pid, signal.SIGINT)
        demo.wait(timeout=30)
    stamp = [s.stamp_latency_ms for s in window]
    callback = [s.latency_ms for s in window]
    core = [s.processing_time_ms for s in window]
    tracking = sum(1 for s in window if s.state_name == "TRACKING")
    print("frames %d in %.1f s (%.1f Hz), %d TRACKING" % (len(window), elapsed, len(window) / elapsed, tracking))
    for name, values in (("image stamp -> ~pose", stamp), ("callback entry -> ~pose", callback),
                         ("estimator core", core)):
        print("%-24s median %6.2f ms  p90 %6.2f ms  max %6.2f ms" %
              (name, statistics.median(values), percentile(values, 0.9), max(values)))


if __name__ == "__main__":
    main()
