#!/usr/bin/python3
"""Soak report for scripts/soak.sh: memory curve of the nodelet manager and unexpected log lines.

Pass: the manager lived to the end, its RSS grew by less than --max-growth-mb (default 1 MB) from
the end of the first bag loop to the end, and the launch output holds no WARN/ERROR line other
than the expected time-jump resets of a looping bag.
"""
import argparse
import csv
import re
import sys

p = argparse.ArgumentParser()
p.add_argument("--rss", required=True)
p.add_argument("--log", required=True)
p.add_argument("--bag-seconds", type=float, required=True)
p.add_argument("--manager-alive", type=int, default=1)
p.add_argument("--max-growth-mb", type=float, default=1.0)
p.add_argument("--ros-log-dir", default="")
p.add_argument("--status-bag", default="", help="the run's /landing_estimator/status and /imu/data, as recorded")
a = p.parse_args()

rows = [(float(r["t_s"]), int(r["rss_kb"])) for r in csv.DictReader(open(a.rss)) if r["rss_kb"]]
if len(rows) < 3:
    print("soak: too few memory samples")
    print("0 passed, 1 failed")
    sys.exit(1)
# "After the first loop": the first sample at least one bag length (+2 s for start-up) in.
first_loop = next((r for r in rows if r[0] >= a.bag_seconds + 2.0), rows[-1])
start, end = rows[0], rows[-1]
peak = max(rows, key=lambda r: r[1])
growth_mb = (end[1] - first_loop[1]) / 1024.0
loops = end[0] / a.bag_seconds if a.bag_seconds > 0 else 0
print(f"soak: {len(rows)} samples over {end[0]:.0f} s (~{loops:.0f} loops of {a.bag_seconds:.1f} s)")
print(f"  RSS start            {start[1] / 1024:8.1f} MB  (t={start[0]:.0f} s)")
print(f"  RSS after first loop {first_loop[1] / 1024:8.1f} MB  (t={first_loop[0]:.0f} s)")
print(f"  RSS end              {end[1] / 1024:8.1f} MB  (t={end[0]:.0f} s)")
print(f"  RSS peak             {peak[1] / 1024:8.1f} MB  (t={peak[0]:.0f} s)")
print(f"  growth after first loop: {growth_mb:+.2f} MB (limit {a.max_growth_mb} MB)")
# A coarse curve: one sample per tenth of the run.
step = max(1, len(rows) // 10)
print("  curve (t s: MB): " + ", ".join(f"{t:.0f}: {kb / 1024:.1f}" for t, kb in rows[::step]))

# Expected on a looping bag: the pipeline's reset, tf2_ros's buffer clear and message_filters'
# queue clear at each jump.
expected = re.compile(r"time jumped back by .* estimator reset|Detected jump back in time of .* Clearing TF buffer|"
                      r"Detected jump back in time\. Clearing the message filters queue")
ansi = re.compile(r"\x1b\[[0-9;]*m|\x1b\][^\x07\n]*(\x07|$)|\]2;.*$")
noise = re.compile(r"^(\.\.\. logging to|Checking log directory|started roslaunch server|SUMMARY|=+$|PARAMETERS|NODES|"
                   r"ROS_MASTER_URI|process\[|setting /run_id|auto-starting|Done checking log|Press Ctrl-C|"
                   r"\[ INFO\]|shutting down processing monitor|\.\.\. shutting down|\[.*\] killing on exit|"
                   r"all processes on machine have died|done$|\s*\*|\s*/\s*$|\s+\w+ \(\w+/\w+\)$|\s*$)")
resets = 0
unexpected = {}
for raw in open(a.log, errors="replace"):
    line = ansi.sub("", raw.rstrip("\n")).strip("\r")
    if expected.search(line):
        resets += 1
        continue
    if noise.match(line) and "WARN" not in line and "ERROR" not in line:
        continue
    # Group by wording: drop the [ WARN] [wall, sim] stamps and numbers.
    key = re.sub(r"\[ *\w+\] \[[0-9., ]+\]: ", "", line)
    key = re.sub(r"[-+]?\d+(\.\d+)?", "N", key)[:160]
    unexpected.setdefault(key, [0, line])[0] += 1
print(f"  expected time-jump lines (pipeline resets, tf2 and message_filters clears): {resets}")
total = sum(v[0] for v in unexpected.values())
print(f"  other log lines: {total} ({len(unexpected)} kinds)")
for key, (count, first) in sorted(unexpected.items(), key=lambda kv: -kv[1][0])[:25]:
    print(f"    {count:5d} x  {first[:220]}")

def degraded_frames(path):
    """Tracked frames that found none of the beacons in view, with how late the IMU was: the
    newest IMU stamp received before the frame's status, against the frame's stamp."""
    import rosbag  # only with a status bag: the report runs without ROS otherwise

    newest_imu, frames, found = None, 0, []
    for topic, msg, t in rosbag.Bag(path).read_messages(topics=["/landing_estimator/status", "/imu/data"]):
        if topic == "/imu/data":
            newest_imu = msg.header.stamp.to_sec()
            continue
        frames += 1
        if msg.state == msg.TRACKING and msg.visible_beacons > 0 and msg.matched_beacons == 0:
            stamp = msg.header.stamp.to_sec()
            imu_lead = None if newest_imu is None else newest_imu - stamp
            found.append((stamp, msg, imu_lead))
    return frames, found


if a.status_bag:
    try:
        frames, found = degraded_frames(a.status_bag)
        print(f"  recorded statuses: {frames}; tracked frames with none of the beacons in view found: {len(found)}")
        for stamp, msg, imu_lead in found[:10]:
            lead = "no IMU yet" if imu_lead is None else f"newest IMU {imu_lead * 1e3:+.0f} ms from the frame"
            print(f"    stamp {stamp:.2f}: {msg.visible_beacons} expected, {msg.detections} lights, "
                  f"{msg.distance_to_landing_point_m:.0f} m out, {lead}, "
                  f"latency {msg.latency_ms:.1f} ms (stamp to publication {msg.stamp_latency_ms:.0f} ms)")
    except Exception as error:  # a truncated bag after a crash must not hide the rest of the report
        print(f"  status bag unreadable: {error}")

ok = a.manager_alive == 1 and growth_mb < a.max_growth_mb and total == 0
if not a.manager_alive:
    print("soak: the nodelet manager died")
print(f"soak: {'PASS' if ok else 'FAIL'}")
print("1 passed, 0 failed" if ok else "0 passed, 1 failed")
sys.exit(0 if ok else 1)
