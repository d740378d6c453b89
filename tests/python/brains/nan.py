"""A brain that answers a NaN turn rate at its robot's 5th frame."""
from levyswarm import Command


class Nan:
    def reset(self, robot_id, params, rng):
        self.robot_id = robot_id
        self.frames = 0

    def step(self, frame):
        self.frames += 1
        if self.robot_id == 1 and self.frames == 5:
            return Command(linear_mps=0.3, angular_radps=float("nan"))
        return Command(linear_mps=0.3)
