"""Robots whose reset() checks that another robot's change to its params did not reach it."""
from levyswarm import Command


class SharedParams:
    def reset(self, robot_id, params, rng):
        if params.get("touched"):
            raise RuntimeError("another robot's params change reached this robot")
        params["touched"] = True

    def step(self, frame):
        return Command(linear_mps=0.2)
