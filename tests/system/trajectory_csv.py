"""Reads a run's --trajectory CSV (sim::RunRecorder's): every body's pose at every step, for the
system tests that check how a robot moved (held still, moved again)."""


def read_trajectory(path):
    """{robot: [(step, time_s, x_m, y_m), ...]} in file order; ValueError on another header."""
    rows = {}
    with open(path) as f:
        header = f.readline().strip().split(",")
        if header[:5] != ["step", "time_s", "robot", "x_m", "y_m"]:
            raise ValueError(f"{path}: trajectory header {header}")
        for line in f:
            c = line.split(",")
            rows.setdefault(int(c[2]), []).append((int(c[0]), float(c[1]), float(c[3]), float(c[4])))
    return rows
