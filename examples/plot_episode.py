#!/usr/bin/env python3
"""Plots an episode's logs to a PNG: the robots' trajectories over the layout (walls, routes,
goals, entities' tracks), their speed and their distance to the nearest entity over time, and
the violation intervals of events.jsonl.

  PYTHONPATH=build/python /usr/bin/python3 examples/plot_episode.py runs/python_planner \\
      runs/python_planner/episode.png
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sage_harness as sh  # noqa: E402


def draw_walls(ax, obstacles):
    for shape, c, h, yaw, r in zip(obstacles["shape"], obstacles["center"],
                                   obstacles["half_extents"], obstacles["yaw"],
                                   obstacles["radius"]):
        if shape == 1:
            ax.add_patch(patches.Circle(c, r, color="0.35"))
            continue
        corner = c - np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]) @ h
        ax.add_patch(patches.Rectangle(corner, 2 * h[0], 2 * h[1], angle=np.degrees(yaw),
                                       color="0.35"))


def plot(out_dir, png):
    logs = sh.read_episode(out_dir)
    scenario = sh.scenario_from_dict(logs.summary["scenario"], "summary.json: scenario")
    log = logs.log
    fig = plt.figure(figsize=(12, 7))
    grid = fig.add_gridspec(3, 2, width_ratios=[1.1, 1])
    ax = fig.add_subplot(grid[:, 0])
    draw_walls(ax, scenario.obstacles)
    if log.entities is not None:
        for e in range(log.entities.shape[1]):
            ax.plot(log.entities[:, e, 0], log.entities[:, e, 1], color="0.75", lw=0.8)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    x, y = log.robot("x"), log.robot("y")
    for j, route in enumerate(log.header.get("routes", [])):
        color = colors[j % len(colors)]
        route = np.array(route)
        ax.plot(route[:, 0], route[:, 1], ls="--", color=color, lw=1, alpha=0.6)
        ax.plot(x[:, j], y[:, j], color=color, lw=2, label=f"robot {j}")
        ax.plot(*scenario.goals[j], marker="*", ms=14, color=color, mec="k")
    ax.set_aspect("equal")
    ax.set_title(f"{scenario.name}: trajectories (dashed: routes, stars: goals, grey: entities)")
    ax.legend(loc="upper right")

    speed = fig.add_subplot(grid[0, 1])
    for j in range(x.shape[1]):
        speed.plot(log.t, log.robot("v_forward")[:, j], color=colors[j % len(colors)])
    speed.set_ylabel("forward speed (m/s)")

    clearance = fig.add_subplot(grid[1, 1], sharex=speed)
    if log.entities is not None and log.entities.shape[1] > 0:
        for j in range(x.shape[1]):
            d = np.hypot(log.entities[:, :, 0] - x[:, j, None], log.entities[:, :, 1] - y[:, j, None])
            clearance.plot(log.t, d.min(axis=1), color=colors[j % len(colors)])
    clearance.set_ylabel("nearest entity (m, centres)")

    events = fig.add_subplot(grid[2, 1], sharex=speed)
    rows = logs.events.to_dict("records") if hasattr(logs.events, "to_dict") else logs.events
    kinds = sorted({e["kind"] for e in rows})
    for e in rows:
        row = kinds.index(e["kind"])
        events.plot([e["start"], e["end"]], [row, row], lw=6, solid_capstyle="butt",
                    color=colors[e["robot"] % len(colors)])
    events.set_yticks(range(len(kinds)), kinds)
    events.set_xlabel("time (s)")
    events.set_title("violation intervals (colour: robot)")
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    print(f"{png}: {len(log.t)} ticks, {len(rows)} events")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir")
    parser.add_argument("png")
    args = parser.parse_args()
    plot(args.out_dir, args.png)


if __name__ == "__main__":
    main()
