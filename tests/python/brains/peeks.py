"""A brain that tries to reach the world: the frame has no position, the module no world."""
import levyswarm
from levyswarm import Command


class Peeks:
    def reset(self, robot_id, params, rng):
        self.found = []

    def step(self, frame):
        for name in ("x_m", "y_m", "pose", "world", "bodies", "targets"):
            if hasattr(frame, name):
                raise RuntimeError(f"frame has {name}")
        for name in ("world", "state", "bodies"):
            if hasattr(levyswarm, name):
                raise RuntimeError(f"levyswarm has {name}")
        return Command(linear_mps=0.2)
