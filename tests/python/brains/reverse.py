"""A brain that backs up, turning slowly: the paper's controller never reverses, so a vehicle
that moves while every command it gets is backwards was driven by this file."""
from levyswarm import Command


class Reverse:
    def reset(self, robot_id, params, rng):
        self.speed_mps = params["speed_mps"]

    def step(self, frame):
        return Command(linear_mps=-0.5 * self.speed_mps, angular_radps=0.1)
