#!/usr/bin/python3
"""Draws one trial: arena, obstacles, targets (found or not, with their radii) and robot paths;
underwater (the scene has depth_m), a side view (x-z) under the top view.

Usage: draw_run.py SCENE.json OUT.png|OUT.svg   (SCENE.json is written by `levyswarm run`)
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as mpatches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.transforms import Affine2D  # noqa: E402


def obstacle_patch(o, ax):
    if o["shape"] == "cylinder":
        return mpatches.Circle((o["x_m"], o["y_m"]), o["radius_m"])
    w, h = 2 * o["half_x_m"], 2 * o["half_y_m"]
    rect = mpatches.Rectangle((-o["half_x_m"], -o["half_y_m"]), w, h)
    rect.set_transform(Affine2D().rotate(o["yaw_rad"]).translate(o["x_m"], o["y_m"]) + ax.transData)
    return rect


def draw_side_view(ax, scene, width, depth):
    """x-z view: seabed, rocks (their x extent and height), paths and targets."""
    ax.add_patch(mpatches.Rectangle((0, -depth), width, depth, color="#dbe9f6", zorder=0))
    ax.axhline(0.0, color="#1f77b4", lw=1.5)
    ax.axhline(-depth, color="#7f6a4f", lw=2)
    for o in scene.get("obstacles") or []:
        if o["shape"] == "cylinder":
            half = o["radius_m"]
        else:
            c, s = abs(math.cos(o["yaw_rad"])), abs(math.sin(o["yaw_rad"]))
            half = c * o["half_x_m"] + s * o["half_y_m"]
        ax.add_patch(mpatches.Rectangle((o["x_m"] - half, -depth), 2 * half, o.get("height_m", 0.0),
                                        facecolor="#8c8c8c", edgecolor="#444444", alpha=0.6))
    paths = scene.get("paths") or []
    depths = scene.get("depth_paths") or []
    cmap = plt.get_cmap("tab10" if len(paths) <= 10 else "viridis")
    for i, (path, zs) in enumerate(zip(paths, depths)):
        color = cmap(i % 10) if len(paths) <= 10 else cmap(i / max(1, len(paths) - 1))
        xs = [p[0] for p in path]
        ax.plot(xs, zs, lw=0.7, color=color, alpha=0.8)
        ax.plot(xs[-1], zs[-1], "o", ms=4, color=color)
    for t in scene.get("targets") or []:
        color = "#2ca02c" if t["found"] else "#d62728"
        ax.plot(t["x_m"], t.get("z_m", -depth), marker="*", ms=12, color=color, mec="black", zorder=5)
    ax.set_xlim(-0.5, width + 0.5)
    ax.set_ylim(-depth - 0.5, 0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title("side view (x-z): surface at z = 0, seabed, rocks", fontsize=9)


def main(scene_file, out_file):
    with open(scene_file) as f:
        scene = json.load(f)
    width, height = scene["arena"]["width_m"], scene["arena"]["height_m"]
    depth = scene.get("depth_m")  # underwater: a side view below the top view
    if depth is None:
        fig, ax = plt.subplots(figsize=(8, 8 * height / width + 0.6))
    else:
        fig, (ax, side) = plt.subplots(2, 1, figsize=(8, 8 * (height + depth) / width + 1.4),
                                       gridspec_kw={"height_ratios": [height, depth]})
    ax.add_patch(mpatches.Rectangle((0, 0), width, height, fill=False, lw=2, color="black"))
    for o in scene.get("obstacles") or []:
        p = obstacle_patch(o, ax)
        p.set_facecolor("#8c8c8c")
        p.set_edgecolor("#444444")
        ax.add_patch(p)

    paths = scene.get("paths") or []
    cmap = plt.get_cmap("tab10" if len(paths) <= 10 else "viridis")
    for i, path in enumerate(paths):
        if not path:
            continue
        color = cmap(i % 10) if len(paths) <= 10 else cmap(i / max(1, len(paths) - 1))
        xs, ys = [p[0] for p in path], [p[1] for p in path]
        ax.plot(xs, ys, lw=0.7, color=color, alpha=0.8)
        ax.plot(xs[0], ys[0], "o", ms=3, color=color)
        ax.add_patch(mpatches.Circle((xs[-1], ys[-1]), scene["robot_radius_m"], color=color, zorder=4))

    for i, t in enumerate(scene.get("targets") or []):
        found = t["found"]
        color = "#2ca02c" if found else "#d62728"
        if found:
            ax.add_patch(mpatches.Circle((t["x_m"], t["y_m"]), scene["pheromone_radius_m"],
                                         color=color, alpha=0.08, zorder=1))
        ax.add_patch(mpatches.Circle((t["x_m"], t["y_m"]), scene["sensing_range_m"], fill=False,
                                     ls="--", lw=0.8, color=color, zorder=2))
        ax.plot(t["x_m"], t["y_m"], marker="*", ms=14, color=color, mec="black", zorder=5)
        label = f"{i}: robot {t['found_by']} at {t['found_at_s']:.0f} s" if found else f"{i}: not found"
        ax.annotate(label, (t["x_m"], t["y_m"]), xytext=(6, 6), textcoords="offset points",
                    fontsize=7, zorder=6)

    status = (f"all found in {scene['search_time_s']:.1f} s" if scene["all_found"]
              else f"not all found by {scene['search_time_s']:.0f} s")
    ax.set_title(f"{scene['title']}: {status}", fontsize=10)
    ax.set_xlim(-0.5, width + 0.5)
    ax.set_ylim(-0.5, height + 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    legend = [
        mpatches.Patch(color="#8c8c8c", label="obstacle"),
        plt.Line2D([], [], marker="*", ls="", color="#2ca02c", mec="black", ms=10, label="target found"),
        plt.Line2D([], [], marker="*", ls="", color="#d62728", mec="black", ms=10, label="target not found"),
        plt.Line2D([], [], ls="--", color="gray", label="sensing range"),
        mpatches.Patch(color="#2ca02c", alpha=0.2, label="pheromone radius"),
    ]
    ax.legend(handles=legend, loc="upper center", bbox_to_anchor=(0.5, -0.07), ncol=5, fontsize=7,
              frameon=False)
    if depth is not None:
        draw_side_view(side, scene, width, depth)
    fig.tight_layout()
    tmp = out_file + ".tmp" + os.path.splitext(out_file)[1]
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, out_file)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
