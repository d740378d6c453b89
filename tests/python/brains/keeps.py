"""A brain that keeps every frame it is given and checks that none changed afterwards (the host
reuses a frame object only while no brain holds it)."""
from levyswarm import Command


class Keeps:
    def reset(self, robot_id, params, rng):
        self.kept = []  # (frame, its step and time when given)

    def step(self, frame):
        for f, step, time_s in self.kept:
            if f.step != step or f.time_s != time_s:
                raise RuntimeError(f"a kept frame changed: step {step} became {f.step}")
        if len(self.kept) < 50:
            self.kept.append((frame, frame.step, frame.time_s))
        return Command(linear_mps=0.2)
