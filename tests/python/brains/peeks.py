"""A brain that looks for more than its frame: the Frame's public attributes must be exactly the
documented readings (docs/python.md's table), with no pose and no map among them."""
from levyswarm import Command

READINGS = {"step", "time_s", "dt_s", "ir_ranges_m", "ir_max_range_m", "neighbours", "beacons",
            "clearance_below_m", "clearance_above_m"}


class Peeks:
    def reset(self, robot_id, params, rng):
        params["speed_mps"] = 99.0  # a brain's own dict: no other robot sees this

    def step(self, frame):
        names = {n for n in dir(frame) if not n.startswith("_")}
        if names != READINGS:
            raise RuntimeError(f"the frame has {sorted(names - READINGS)}, lacks {sorted(READINGS - names)}")
        for n in frame.neighbours:
            if {a for a in dir(n) if not a.startswith("_")} != {"id", "range_m", "bearing_rad", "elevation_rad"}:
                raise RuntimeError(f"a neighbour reading has {dir(n)}")
        return Command(linear_mps=0.2)
