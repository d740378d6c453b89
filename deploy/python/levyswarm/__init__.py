"""levyswarm from Python (docs/python.md).

A brain is a class with ``reset(robot_id, params, rng)`` and ``step(frame) -> Command``; run
it with ``levyswarm run SCENARIO --brain python:FILE:CLASS`` (distributed or ``--embedded``),
or with ``levyswarm.run(SCENARIO, brain="python:FILE:CLASS")`` here.

The brain's types (Frame, Neighbour, Beacon, Command, Rng) load at once and are light; the
trial runner (run, run_with_poses, ConfigError) loads on first use.
"""

import json as _json

from ._brain import Beacon, Command, Frame, Neighbour, Rng  # noqa: F401
from .experiments import Experiment, load_experiment  # noqa: F401

__all__ = ["Beacon", "Command", "ConfigError", "Experiment", "Frame", "Neighbour", "Rng",
           "load_experiment", "run", "run_with_poses"]


def __getattr__(name):
    if name == "ConfigError":
        from . import _core
        return _core.ConfigError
    raise AttributeError(f"module 'levyswarm' has no attribute {name!r}")


def _settings(set):
    """{key: value} (values as YAML, written here as JSON, which YAML reads) or ["KEY=VALUE"]."""
    if set is None:
        return []
    if isinstance(set, dict):
        return [f"{k}={_json.dumps(v)}" for k, v in set.items()]
    if isinstance(set, (list, tuple)) and all(isinstance(s, str) for s in set):
        return list(set)
    raise TypeError("set must be a dict {key: value} or a list of 'KEY=VALUE' strings")


def _args(scenario, seed, set, max_time_s, brain, robots, targets, strategy, step_deadline_s):
    return dict(scenario=str(scenario), seed=seed, sets=_settings(set), max_time_s=max_time_s,
                brain=brain, robots=robots, targets=targets, strategy=strategy,
                step_deadline_s=step_deadline_s)


def run(scenario, seed=None, set=None, max_time_s=None, brain=None, robots=None, targets=None,
        strategy=None, step_deadline_s=5.0):
    """One embedded trial; its result as ``levyswarm run --embedded`` prints it, as a dict.

    scenario: a scenario YAML file. seed, max_time_s (simulated s), robots, targets, strategy:
    as the command line's --seed, --max-time, ... set: {key: value} like --set KEY=VALUE.
    brain: "python:FILE:CLASS" (a Python brain; None: the paper's controller).
    Raises levyswarm.ConfigError (a ValueError) with the command line's message on bad input.
    """
    from . import _core
    return _json.loads(_core.run_json(**_args(scenario, seed, set, max_time_s, brain, robots,
                                              targets, strategy, step_deadline_s)))


def run_with_poses(scenario, seed=None, set=None, max_time_s=None, brain=None, robots=None,
                   targets=None, strategy=None, step_deadline_s=5.0, every=1):
    """As run(), and the bodies' poses without a CSV: (result, times, poses).

    times: numpy array (frames,), simulated seconds after each kept step; poses: numpy array
    (frames, robots, 4) of (x_m, y_m, z_m, yaw_rad), every ``every``-th physics step.
    """
    from . import _core
    line, times, poses = _core.run_poses(**_args(scenario, seed, set, max_time_s, brain, robots,
                                                 targets, strategy, step_deadline_s), every=every)
    return _json.loads(line), times, poses
