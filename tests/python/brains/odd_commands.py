"""Brains whose answers are odd in ways a type check alone would miss."""
from levyswarm import Command


class MyCommand(Command):
    pass


class Subclass:
    """Answers a subclass of Command: accepted, read through the checked cast."""

    def reset(self, robot_id, params, rng):
        pass

    def step(self, frame):
        return MyCommand(linear_mps=0.2)


class Uninitialised:
    """Robot 0 answers a Command whose __init__ never ran: a fault, not a crash."""

    def reset(self, robot_id, params, rng):
        self.robot_id = robot_id

    def step(self, frame):
        if self.robot_id == 0:
            return Command.__new__(Command)
        return Command(linear_mps=0.2)


class Unprintable(Exception):
    def __str__(self):
        raise ValueError("no message")


class BadMessage:
    """Robot 0 raises an exception whose __str__ raises: still one line, not a crash."""

    def reset(self, robot_id, params, rng):
        self.robot_id = robot_id

    def step(self, frame):
        if self.robot_id == 0:
            raise Unprintable()
        return Command(linear_mps=0.2)
