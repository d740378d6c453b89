"""Robot 0 raises KeyboardInterrupt at its 10th frame, as Ctrl-C does inside a step."""
from levyswarm import Command


class Interrupts:
    def reset(self, robot_id, params, rng):
        self.robot_id = robot_id
        self.frames = 0

    def step(self, frame):
        self.frames += 1
        if self.robot_id == 0 and self.frames == 10:
            raise KeyboardInterrupt
        return Command(linear_mps=0.2)
