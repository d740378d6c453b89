#!/usr/bin/python3
"""Draws the 3D scene of a recording (its /swarm/scene and /swarm/transforms channels,
foxglove.SceneUpdate and FrameTransform in JSON) as Foxglove's 3D panel would show it, with
matplotlib: every entity as last updated before a time, in the frames of that time.

  /usr/bin/python3 docs/images/foxglove_scene.py run.mcap out.png [--at SECONDS] [--title TEXT]

Reads the MCAP file itself (uncompressed chunks, as levyswarm writes them); needs numpy and
matplotlib only.
"""
import argparse
import json
import math
import struct

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402


def records(buf):
    """(opcode, body) of every record, chunks opened."""
    at = 8
    while at + 9 <= len(buf):
        op, n = struct.unpack_from("<BQ", buf, at)
        body = buf[at + 9:at + 9 + n]
        at += 9 + n
        if op == 0x06:  # Chunk: times, size, crc, compression, records
            clen = struct.unpack_from("<I", body, 28)[0]
            rlen = struct.unpack_from("<Q", body, 32 + clen)[0]
            inner = body[40 + clen:40 + clen + rlen]
            yield from records(b"\0" * 8 + inner)
        else:
            yield op, body


def scenes(path):
    """(log time ns, topic, message) of every message on /swarm/scene and /swarm/transforms."""
    buf = open(path, "rb").read()
    wanted = {}
    for op, body in records(buf):
        if op == 0x04:  # Channel: id, schema id, topic
            cid = struct.unpack_from("<H", body, 0)[0]
            tlen = struct.unpack_from("<I", body, 4)[0]
            topic = body[8:8 + tlen].decode()
            if topic in ("/swarm/scene", "/swarm/transforms"):
                wanted[cid] = topic
        elif op == 0x05:  # Message
            cid, _seq, log_time, _pub = struct.unpack_from("<HIQQ", body, 0)
            if cid in wanted:
                yield log_time, wanted[cid], json.loads(body[22:])


def rot(q):
    x, y, z, w = q["x"], q["y"], q["z"], q["w"]
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


FRAMES = {}  # frame id -> its pose in world, from the transforms


def place(points, pose, frame="world"):
    p = pose["position"]
    pts = points @ rot(pose["orientation"]).T + np.array([p["x"], p["y"], p["z"]])
    if frame != "world":
        f = FRAMES[frame]
        pts = pts @ rot(f["rotation"]).T + np.array([f["translation"][k] for k in "xyz"])
    return pts


def rgba(c):
    return (c["r"], c["g"], c["b"], c["a"])


def draw_cube(ax, c, frame="world"):
    s = c["size"]
    hx, hy, hz = s["x"] / 2, s["y"] / 2, s["z"] / 2
    v = np.array([[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    v = place(v, c["pose"], frame)
    faces = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]]
    ax.add_collection3d(Poly3DCollection([v[f] for f in faces], facecolor=rgba(c["color"]),
                                         edgecolor=(0, 0, 0, 0.15 * c["color"]["a"]), linewidth=0.3))


def draw_cylinder(ax, c, frame="world", n=24):
    s = c["size"]
    a = np.linspace(0, 2 * math.pi, n, endpoint=False)
    ring = np.stack([np.cos(a) * s["x"] / 2, np.sin(a) * s["y"] / 2], axis=1)
    bottom = place(np.column_stack([ring, np.full(n, -s["z"] / 2)]), c["pose"], frame)
    top = place(np.column_stack([ring, np.full(n, s["z"] / 2)]), c["pose"], frame)
    sides = [[bottom[i], bottom[(i + 1) % n], top[(i + 1) % n], top[i]] for i in range(n)]
    ax.add_collection3d(Poly3DCollection(sides + [top, bottom], facecolor=rgba(c["color"]), edgecolor="none"))


def draw_sphere(ax, c, frame="world", n=12):
    d = c["size"]["x"] / 2
    u, v = np.meshgrid(np.linspace(0, 2 * math.pi, n), np.linspace(0, math.pi, n))
    p = place(np.zeros((1, 3)), c["pose"], frame)[0]
    ax.plot_surface(p[0] + d * np.cos(u) * np.sin(v), p[1] + d * np.sin(u) * np.sin(v),
                    p[2] + d * np.cos(v), color=rgba(c["color"]), linewidth=0, shade=c["color"]["a"] > 0.5)


def draw_arrow(ax, a, frame="world"):
    tip = place(np.array([[0, 0, 0], [a["shaft_length"] + a["head_length"], 0, 0]]), a["pose"], frame)
    ax.plot(tip[:, 0], tip[:, 1], tip[:, 2], color=rgba(a["color"]), linewidth=1.5)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("recording")
    ap.add_argument("png")
    ap.add_argument("--at", type=float, default=None, help="simulated seconds (default: the end)")
    ap.add_argument("--title", default="")
    ap.add_argument("--elev", type=float, default=32)
    ap.add_argument("--azim", type=float, default=-58)
    a = ap.parse_args()
    # Entities by id, replaced by every later update, as the 3D panel keeps them.
    entities, stamp = {}, 0
    for t, topic, m in scenes(a.recording):
        if a.at is not None and t > a.at * 1e9:
            break
        if topic == "/swarm/transforms":
            FRAMES[m["child_frame_id"]] = m
            continue
        for e in m["entities"]:
            entities[e["id"]] = e
        stamp = t
    if not entities:
        raise SystemExit(f"{a.recording}: no /swarm/scene messages")
    fig = plt.figure(figsize=(8, 6.4), dpi=110)
    # Painted in order (matplotlib sorts whole collections by depth, which buries small things
    # under the floor): the arena, then targets, then robots; translucent water last.
    ax = fig.add_subplot(projection="3d", computed_zorder=False)
    order = sorted(entities.values(), key=lambda e: (0 if e["id"] == "arena" else 1 if e["id"].startswith("target") else 2))
    surface = None
    if "arena" in entities and entities["arena"]["cubes"] and entities["arena"]["cubes"][-1]["color"]["a"] < 0.5:
        surface = entities["arena"]["cubes"][-1]
    for e in order:
        if surface is not None and e["id"] == "arena":
            e = dict(e, cubes=e["cubes"][:-1])
        f = e["frame_id"]
        for c in e["cubes"]:
            draw_cube(ax, c, f)
        for c in e["cylinders"]:
            draw_cylinder(ax, c, f)
        for c in e["spheres"]:
            draw_sphere(ax, c, f)
        for c in e["arrows"]:
            draw_arrow(ax, c, f)
        for c in e["texts"]:
            p = place(np.zeros((1, 3)), c["pose"], f)[0]
            ax.text(p[0], p[1], p[2], c["text"], fontsize=7)
    if surface is not None:
        draw_cube(ax, surface)
    floor = entities["arena"]["cubes"][0]
    s, p = floor["size"], floor["pose"]["position"]
    ax.set_xlim(p["x"] - s["x"] / 2, p["x"] + s["x"] / 2)
    ax.set_ylim(p["y"] - s["y"] / 2, p["y"] + s["y"] / 2)
    zs = [c["pose"]["position"]["z"] for e in entities.values() for c in e["cubes"]]
    z0, z1 = min(min(zs), -0.1), max(max(zs), 0.5)
    ax.set_zlim(z0, z1)
    ax.set_zticks(sorted({round(z0), 0}) if z1 - z0 > 2 else [0, 0.25])
    ax.set_box_aspect((s["x"], s["y"], max(2.0, (z1 - z0))))
    ax.view_init(elev=a.elev, azim=a.azim)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(f"{a.title}  t = {max(stamp, max((f['timestamp']['sec'] + f['timestamp']['nsec'] / 1e9) * 1e9 for f in FRAMES.values())) / 1e9:.2f} s".strip(), fontsize=10)
    fig.tight_layout()
    fig.savefig(a.png)


if __name__ == "__main__":
    main()
