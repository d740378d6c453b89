"""A brain that answers a tuple instead of a Command, from its robot's 10th frame."""
from levyswarm import Command


class WrongType:
    def reset(self, robot_id, params, rng):
        self.robot_id = robot_id
        self.frames = 0

    def step(self, frame):
        self.frames += 1
        if self.robot_id == 2 and self.frames >= 10:
            return (0.3, 0.0)
        return Command(linear_mps=0.3)
