#!/usr/bin/python3
"""Pictures of one landing from the per-frame CSV of landing_bag_eval.

Writes into OUTPUT_DIR (default: the CSV's directory):
  landing_overview.png    everything below on one page
  landing_trajectory.png  top view (x-y, with the beacons) and side view (x-z), estimated vs true,
                          as in the paper's Fig. 6
  landing_errors.png      position and attitude error against the distance to the landing point
  landing_state.png       estimator state and beacon counts over time

Usage: plot_landing.py FRAMES.csv [--params ESTIMATOR_PARAMS.yaml] [--output-dir DIR] [--title T]
"""

import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

# The paper's Table 1: (distance m, max position deviation m, max orientation deviation deg).
PAPER_TABLE_1 = [(500.0, 4.12, 5.3), (100.0, 1.52, 1.5), (10.0, 0.15, 0.1)]
STATES = ["INITIALIZING", "TRACKING", "LOST"]
STATE_COLOURS = {"INITIALIZING": "tab:orange", "TRACKING": "tab:green", "LOST": "tab:red"}
TRUE_STYLE = dict(color="black", linewidth=1.6, label="true")
ESTIMATE_STYLE = dict(color="tab:blue", linewidth=1.4, linestyle="--", label="estimated")
# Below this distance the log axis stops; touchdown happens at 0.
MIN_PLOT_DISTANCE_M = 0.5


def read_frames(path):
    """Columns of the CSV as numpy arrays (floats, NaN for empty cells; the text columns as strings)."""
    with open(path, newline="") as stream:
        rows = list(csv.DictReader(stream))
    if not rows:
        sys.exit("plot_landing: %s has no frames" % path)
    columns = {}
    for name in rows[0].keys():
        if name in ("state", "integrity_verdict"):
            columns[name] = np.array([row[name] for row in rows])
        else:
            columns[name] = np.array([float(row[name]) if row[name] else np.nan for row in rows])
    return columns


def read_beacons(params_path):
    """Beacon (x, y) positions from an estimator parameter file, or None."""
    if not params_path:
        return None
    import yaml

    with open(params_path) as stream:
        params = yaml.safe_load(stream) or {}
    beacons = (params.get("runway") or {}).get("beacons") or params.get("runway/beacons")
    return np.array(beacons, dtype=float).reshape(-1, 2) if beacons else None


def has_truth(frames):
    return bool(np.isfinite(frames["true_x"]).any())


def plot_top_view(ax, frames, beacons):
    if has_truth(frames):
        ax.plot(frames["true_x"], frames["true_y"], **TRUE_STYLE)
    ax.plot(frames["x"], frames["y"], **ESTIMATE_STYLE)
    if beacons is not None:
        ax.scatter(beacons[:, 0], beacons[:, 1], marker="*", s=70, color="goldenrod",
                   edgecolor="black", linewidth=0.4, zorder=3, label="beacons")
    ax.plot([0], [0], marker="+", markersize=12, color="tab:red", linestyle="none",
            label="landing point")
    ax.set_title("Top view")
    ax.set_xlabel("x along the runway [m]")
    ax.set_ylabel("y (left) [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)


def plot_side_view(ax, frames):
    if has_truth(frames):
        ax.plot(frames["true_x"], frames["true_z"], **TRUE_STYLE)
    ax.plot(frames["x"], frames["z"], **ESTIMATE_STYLE)
    ax.axhline(0.0, color="saddlebrown", linewidth=1.0, alpha=0.6)
    ax.set_title("Side view")
    ax.set_xlabel("x along the runway [m]")
    ax.set_ylabel("height z [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)


def approach_and_rollout(frames):
    """Masks of the frames before and after passing the landing point (true x <= 0 / > 0)."""
    approach = frames["true_x"] <= 0.0
    return approach, ~approach & np.isfinite(frames["true_x"])


def shade_bands(ax):
    for distance, _, _ in PAPER_TABLE_1:
        half_width = max(0.1 * distance, 5.0)
        ax.axvspan(max(distance - half_width, MIN_PLOT_DISTANCE_M), distance + half_width,
                   color="grey", alpha=0.12, linewidth=0)


def setup_distance_axis(ax):
    ax.set_xscale("log")
    ax.invert_xaxis()  # the approach runs left to right
    ax.set_xlabel("true distance to the landing point [m] (shaded: report bands)")
    ax.grid(True, which="both", alpha=0.25)


def plot_no_truth(ax, title):
    ax.text(0.5, 0.5, "no ground truth in this run", ha="center", va="center",
            transform=ax.transAxes, fontsize=11, color="grey")
    ax.set_title(title)
    ax.set_xticks([])
    ax.set_yticks([])


def rolling_rms(values, frames_per_window):
    """RMS over a centred window of frames, ignoring NaN (a readable line through noisy errors)."""
    finite = np.isfinite(values)
    kernel = np.ones(max(int(frames_per_window), 1))
    sums = np.convolve(np.where(finite, values, 0.0) ** 2, kernel, mode="same")
    counts = np.convolve(finite.astype(float), kernel, mode="same")
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.sqrt(sums / counts)


def frames_per_second(frames):
    steps = np.diff(frames["stamp"])
    steps = steps[steps > 0]
    return 1.0 / np.median(steps) if steps.size else 1.0


def plot_error_against_distance(ax, frames, series, bound, paper_values, unit, title):
    """Per-frame errors as dots, their 1 s rolling RMS as lines, for the approach only.
    series: (values, colour, label); bound: (values, style, label) lines drawn as they are."""
    if not has_truth(frames):
        return plot_no_truth(ax, title)
    distance = np.maximum(frames["true_distance_m"], MIN_PLOT_DISTANCE_M)
    approach, _ = approach_and_rollout(frames)
    window = frames_per_second(frames)
    shade_bands(ax)
    for values, colour, label in series:
        ax.scatter(distance[approach], values[approach], s=2, color=colour, alpha=0.25, linewidths=0)
        ax.plot(distance[approach], rolling_rms(values, window)[approach], color=colour,
                linewidth=1.3, label=label + " (1 s RMS; dots: frames)")
    for values, style, label in bound:
        if np.isfinite(values[approach]).any():
            ax.plot(distance[approach], values[approach], linewidth=1.0, label=label, **style)
    ax.scatter([entry[0] for entry in PAPER_TABLE_1], paper_values, marker="D", s=40,
               color="tab:red", zorder=4, label="paper Table 1 (max)")
    ax.set_yscale("log")
    # Errors that happen to cross zero would stretch the log axis over decades of nothing.
    errors = np.concatenate([values[approach] for values, _, _ in series])
    errors = errors[np.isfinite(errors) & (errors > 0)]
    if errors.size:
        ax.set_ylim(bottom=min(np.percentile(errors, 2), min(paper_values)) / 2)
    setup_distance_axis(ax)
    ax.set_ylabel("error [%s]" % unit)
    ax.set_title(title + " (approach, before the landing point)")
    ax.legend(loc="upper right", fontsize=7)


def plot_position_error(ax, frames):
    sigma_3d = np.sqrt(frames["var_x"] + frames["var_y"] + frames["var_z"])
    plot_error_against_distance(
        ax, frames,
        series=[(frames["err_3d"], "tab:blue", "3-D"),
                (np.abs(frames["err_z"]), "tab:purple", "vertical")],
        bound=[(3.0 * sigma_3d, dict(color="tab:green", linestyle=":"), "3 sigma, published (3-D)"),
               (frames["position_bound_m"], dict(color="tab:brown", linestyle="-."),
                "Cramer-Rao bound")],
        paper_values=[entry[1] for entry in PAPER_TABLE_1], unit="m", title="Position error")


def plot_attitude_error(ax, frames):
    plot_error_against_distance(
        ax, frames,
        series=[(np.abs(frames["err_yaw_deg"]), "tab:blue", "|yaw|"),
                (np.abs(frames["err_pitch_deg"]), "tab:orange", "|pitch|"),
                (np.abs(frames["err_roll_deg"]), "tab:green", "|roll|")],
        bound=[(3.0 * np.degrees(np.sqrt(frames["var_yaw"])), dict(color="tab:blue", linestyle=":"),
                "3 sigma yaw, published")],
        paper_values=[entry[2] for entry in PAPER_TABLE_1], unit="deg", title="Attitude error")


def plot_state(ax, frames):
    time = frames["stamp"] - frames["stamp"][0]
    level = np.array([STATES.index(s) if s in STATES else np.nan for s in frames["state"]])
    ax.step(time, level, where="post", color="black", linewidth=1.0)
    for index, state in enumerate(STATES):
        mask = level == index
        ax.scatter(time[mask], level[mask], s=6, color=STATE_COLOURS[state], zorder=3)
    ax.set_yticks(range(len(STATES)))
    ax.set_yticklabels(STATES)
    ax.set_ylim(-0.5, len(STATES) - 0.5)
    ax.set_xlabel("time since the first frame [s]")
    ax.set_title("Estimator state and beacons")
    ax.grid(True, axis="x", alpha=0.3)
    counts = ax.twinx()
    counts.plot(time, frames["visible"], color="tab:blue", linewidth=0.8, alpha=0.8,
                label="visible beacons")
    counts.plot(time, frames["matched"], color="tab:orange", linewidth=0.8, alpha=0.8,
                label="matched beacons")
    counts.set_ylabel("beacons")
    counts.set_ylim(bottom=0)
    counts.legend(loc="lower right", fontsize=7)


def save(figure, path):
    figure.savefig(path, dpi=110)
    plt.close(figure)
    print("plot_landing: wrote %s" % path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("csv", help="per-frame CSV written by landing_bag_eval --csv")
    parser.add_argument("--params", help="estimator parameter YAML, for the beacons in the top view")
    parser.add_argument("--output-dir", help="where the PNGs go (default: next to the CSV)")
    parser.add_argument("--title", help="figure title (default: the CSV's file name)")
    args = parser.parse_args()

    frames = read_frames(args.csv)
    beacons = read_beacons(args.params)
    output_dir = args.output_dir or os.path.dirname(os.path.abspath(args.csv))
    os.makedirs(output_dir, exist_ok=True)
    title = args.title or os.path.basename(args.csv)

    overview = plt.figure(figsize=(14, 15))
    grid = overview.add_gridspec(4, 2, height_ratios=[1.1, 1.0, 1.2, 0.8])
    plot_top_view(overview.add_subplot(grid[0, :]), frames, beacons)
    plot_side_view(overview.add_subplot(grid[1, :]), frames)
    plot_position_error(overview.add_subplot(grid[2, 0]), frames)
    plot_attitude_error(overview.add_subplot(grid[2, 1]), frames)
    plot_state(overview.add_subplot(grid[3, :]), frames)
    overview.suptitle(title)
    overview.tight_layout(rect=(0, 0, 1, 0.98))
    save(overview, os.path.join(output_dir, "landing_overview.png"))

    trajectory, (top, side) = plt.subplots(2, 1, figsize=(12, 8))
    plot_top_view(top, frames, beacons)
    plot_side_view(side, frames)
    trajectory.suptitle(title)
    trajectory.tight_layout(rect=(0, 0, 1, 0.97))
    save(trajectory, os.path.join(output_dir, "landing_trajectory.png"))

    errors, (position, attitude) = plt.subplots(1, 2, figsize=(14, 5.5))
    plot_position_error(position, frames)
    plot_attitude_error(attitude, frames)
    errors.suptitle(title)
    errors.tight_layout(rect=(0, 0, 1, 0.95))
    save(errors, os.path.join(output_dir, "landing_errors.png"))

    state, axis = plt.subplots(figsize=(12, 3.5))
    plot_state(axis, frames)
    state.tight_layout()
    save(state, os.path.join(output_dir, "landing_state.png"))


if __name__ == "__main__":
    main()
