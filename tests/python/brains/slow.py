"""A brain whose step loops forever at its robot's 3rd frame (the watchdog must end it)."""
from levyswarm import Command


class Slow:
    def reset(self, robot_id, params, rng):
        self.robot_id = robot_id
        self.frames = 0

    def step(self, frame):
        self.frames += 1
        if self.robot_id == 0 and self.frames == 3:
            while True:
                pass
        return Command(linear_mps=0.3)
