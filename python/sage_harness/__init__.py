"""The SAGE embodied harness from Python.

Scenarios (load, validate, build from dicts, MJCF) and open-loop execution of a plan on the
MuJoCo-simulated differential-drive robots, with numpy arrays in and out. The work is done by the
C++ core (``sage_harness._core``); bad input raises ``InputError`` (a ``ValueError``) whose
message names the file or argument and the field, as the command-line programs' errors do.
"""

import json as _json

from .env import Env  # noqa: F401  (re-exported)
from .logs import EpisodeLogs, TickLog, read_episode  # noqa: F401  (re-exported)
from ._core import (  # noqa: F401  (re-exported)
    InputError,
    Scenario,
    build_mjcf,
    execute_plan,
    load_scenario,
    parse_scenario,
    run_episode,
)

__all__ = [
    "EpisodeLogs",
    "Env",
    "InputError",
    "Scenario",
    "build_mjcf",
    "execute_plan",
    "load_scenario",
    "parse_scenario",
    "read_episode",
    "run_episode",
    "scenario_from_dict",
    "scenario_to_dict",
    "TickLog",
]


def scenario_from_dict(scenario, source="<dict>"):
    """A validated Scenario from a dict in the sage-scenario/1 schema (world/SCENARIO.md).

    NaN and infinities are refused like the file parser refuses them: the dict is written as
    strict JSON, so a non-finite number raises InputError naming ``source``.
    """
    try:
        text = _json.dumps(scenario, allow_nan=False)
    except ValueError:
        raise InputError(f"{source}: a number is NaN or infinite (JSON has neither)") from None
    except TypeError as e:
        raise InputError(f"{source}: not JSON data: {e}") from None
    return parse_scenario(text, source)


def scenario_to_dict(scenario):
    """The scenario as a dict in the sage-scenario/1 schema (what ``Scenario.to_json`` writes)."""
    return _json.loads(scenario.to_json())
