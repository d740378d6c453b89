"""A 3D brain: surge ahead, climb or dive back into the middle of the water column, yaw at a
drawn rate; claims what it reaches. Checks that 3D frames and commands cross unchanged."""
import math

from levyswarm import Command


class Swimmer:
    def reset(self, robot_id, params, rng):
        assert params["three_d"], "a 3D brain"
        self.rng = rng
        self.p = params
        self.yaw = 0.0

    def step(self, frame):
        for b in frame.beacons:
            if not b.repelling:
                if b.range_m <= self.p["catch_range_m"]:
                    return Command(claim=b.target_id)
                return Command(linear_mps=0.5 * self.p["speed_mps"], angular_radps=2.0 * b.bearing_rad,
                               vertical_mps=self.p["max_vertical_mps"] * math.sin(b.elevation_rad))
        if frame.step % 100 == 0:
            self.yaw = self.rng.uniform(-0.5, 0.5)
        heave = 0.0
        if frame.clearance_below_m < 2.0:
            heave = self.p["max_vertical_mps"]
        elif frame.clearance_above_m < 2.0:
            heave = -self.p["max_vertical_mps"]
        return Command(linear_mps=self.p["speed_mps"], angular_radps=self.yaw, vertical_mps=heave)
