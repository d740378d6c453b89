"""An experiment folder (``levyswarm experiment``, ``levyswarm report``) read back."""

import json
import os
from dataclasses import dataclass, field


@dataclass
class Experiment:
    """What DIR holds: the manifest, every finished trial, and the report's summary."""

    folder: str
    manifest: dict
    trials: list = field(default_factory=list)  #: trial records (DIR/trials/*.json), by file name
    summary: dict = None  #: DIR/summary.json (``levyswarm report DIR``), or None before a report

    @property
    def name(self):
        return self.manifest.get("name", os.path.basename(os.path.normpath(self.folder)))

    def times(self, **match):
        """[(search_time_s, censored)] of the trials whose record matches every key=value given
        (top-level keys such as strategy= or condition=, or factors' keys), in file order."""
        out = []
        for t in self.trials:
            factors = t.get("factors", {})
            if all(t.get(k, factors.get(k)) == v for k, v in match.items()):
                out.append((t["run"]["search_time_s"], bool(t["censored"])))
        return out

    def groups(self, *keys):
        """The distinct values of keys (e.g. "strategy", "targets") over the trials, sorted."""
        seen = set()
        for t in self.trials:
            factors = t.get("factors", {})
            seen.add(tuple(t.get(k, factors.get(k)) for k in keys))
        return sorted(seen, key=lambda v: tuple(str(x) for x in v))


def load_experiment(folder):
    """Reads DIR's experiment.json, trials/*.json and summary.json (if a report was made).

    Raises FileNotFoundError when DIR holds no experiment, ValueError naming the file that is
    not valid JSON.
    """
    folder = os.fspath(folder)
    manifest_file = os.path.join(folder, "experiment.json")
    if not os.path.isfile(manifest_file):
        raise FileNotFoundError(f"{folder}: no experiment.json (not a levyswarm experiment folder)")

    def read(path):
        try:
            with open(path, encoding="utf-8") as f:
                return json.load(f)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: not valid JSON ({e})") from None

    exp = Experiment(folder=folder, manifest=read(manifest_file))
    trials_dir = os.path.join(folder, "trials")
    if os.path.isdir(trials_dir):
        for name in sorted(os.listdir(trials_dir)):
            if name.endswith(".json"):
                exp.trials.append(read(os.path.join(trials_dir, name)))
    summary_file = os.path.join(folder, "summary.json")
    if os.path.isfile(summary_file):
        exp.summary = read(summary_file)
    return exp
