"""A ballistic walk as a levyswarm brain (docs/python.md): straight ahead until a wall, an
obstacle or a robot is in front, then a turn in place by a uniformly drawn angle, then straight
again. A target heard is approached and claimed; found targets' pheromone is ignored.

    levyswarm run config/paper.yaml --brain python:examples/python/ballistic.py:Ballistic
"""

import math

from levyswarm import Command


class Ballistic:
    def reset(self, robot_id, params, rng):
        self.rng = rng  # the robot's own seeded stream: the only randomness a brain may use
        self.speed_mps = params["speed_mps"]
        self.turn_radps = params["max_turn_rate_radps"]
        self.catch_range_m = params["catch_range_m"]
        self.ir_threshold_m = params["ir_threshold_m"]
        # The IR sensors that look ahead (within 1.1 rad of forward), by index.
        self.ahead = [i for i, a in enumerate(params["ir_angles_rad"]) if abs(a) < 1.1]
        self.turn_left_s = 0.0  # time left in the current turn, s
        self.turn_rate_radps = 0.0

    def step(self, frame):
        # An unfound target heard: face it, drive to it, claim it within catch range.
        for b in frame.beacons:
            if not b.repelling:
                if b.range_m <= self.catch_range_m:
                    return Command(claim=b.target_id)
                if abs(b.bearing_rad) > 0.15:
                    return Command(angular_radps=math.copysign(self.turn_radps, b.bearing_rad))
                return Command(linear_mps=self.speed_mps, angular_radps=3.0 * b.bearing_rad)
        if self.turn_left_s > 0.0:
            self.turn_left_s -= frame.dt_s
            return Command(angular_radps=self.turn_rate_radps)
        ir = frame.ir_ranges_m
        if any(ir[i] < self.ir_threshold_m for i in self.ahead):
            angle = self.rng.uniform(-math.pi, math.pi)
            self.turn_rate_radps = math.copysign(self.turn_radps, angle)
            self.turn_left_s = abs(angle) / self.turn_radps
            return Command(angular_radps=self.turn_rate_radps)
        return Command(linear_mps=self.speed_mps)
