"""Reading an episode's logs (what sage_run, run_episode and Env write) into Python.

``read_episode(out_dir)`` returns an ``EpisodeLogs``: ``summary`` (summary.json as a dict),
``robots`` (robots.csv, one row per robot and 50 Hz control tick), ``events`` (events.jsonl, one
row per contact, margin breach, intrusion or kinematic violation interval) and ``log`` (log.jsonl
as arrays). ``robots`` and ``events`` are pandas DataFrames where pandas is installed, else a
numpy structured array and a list of dicts.
"""

import dataclasses
import json
import os

import numpy as np

try:
    import pandas as _pandas
except ImportError:  # pandas is optional
    _pandas = None


@dataclasses.dataclass
class TickLog:
    """log.jsonl as arrays. header: its first record (schema, config, fields, routes).
    t [T] (s); robots [T, N_r, F] in the order of robot_fields; entities [T, N_e, 3]
    (x, y, heading) when entities were logged, else None."""

    header: dict
    t: np.ndarray
    robots: np.ndarray
    robot_fields: list
    entities: object
    entity_fields: list

    def robot(self, field):
        """One robot field over time, [T, N_r] (e.g. "goal_distance", "v_forward")."""
        return self.robots[:, :, self.robot_fields.index(field)]


@dataclasses.dataclass
class EpisodeLogs:
    out_dir: str
    summary: dict
    robots: object
    events: object
    log: TickLog


def _read_robots_csv(path):
    if _pandas is not None:
        return _pandas.read_csv(path)
    return np.genfromtxt(path, delimiter=",", names=True, dtype=np.float64, ndmin=1)


def _read_events(path):
    with open(path) as f:
        events = [json.loads(line) for line in f if line.strip()]
    if _pandas is not None:
        return _pandas.DataFrame(events)
    return events


def _read_tick_log(path):
    with open(path) as f:
        header = json.loads(f.readline())
        if header.get("type") != "header":
            raise ValueError(f"{path}: the first record is not the log header")
        times, robots, entities = [], [], []
        for line in f:
            if not line.strip():
                continue
            record = json.loads(line)
            if "t" not in record:
                continue  # not a tick (the log may end with a closing record)
            times.append(record["t"])
            robots.append(record["r"])
            if "e" in record:
                entities.append(record["e"])
    fields = header.get("robot_fields", [])
    entity_fields = header.get("entity_fields", [])
    robot_array = np.array(robots, dtype=np.float64).reshape(len(times), -1, len(fields))
    entity_array = None
    if entities and len(entities) == len(times):
        entity_array = np.array(entities, dtype=np.float64).reshape(len(times), -1,
                                                                    len(entity_fields))
    return TickLog(header, np.array(times, dtype=np.float64), robot_array, fields, entity_array,
                   entity_fields)


def read_episode(out_dir):
    """The logs of the episode written to ``out_dir`` (see the module's docstring)."""
    out_dir = os.fspath(out_dir)
    path = lambda name: os.path.join(out_dir, name)  # noqa: E731
    with open(path("summary.json")) as f:
        summary = json.load(f)
    return EpisodeLogs(out_dir, summary, _read_robots_csv(path("robots.csv")),
                       _read_events(path("events.jsonl")), _read_tick_log(path("log.jsonl")))
