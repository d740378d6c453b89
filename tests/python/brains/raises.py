"""A brain whose step raises at its robot's 40th frame (tests/python: a fault is one line)."""
from levyswarm import Command


class Raises:
    def reset(self, robot_id, params, rng):
        self.robot_id = robot_id
        self.frames = 0

    def step(self, frame):
        self.frames += 1
        if self.robot_id == 3 and self.frames == 40:
            return 1 / 0
        return Command(linear_mps=0.3)
