"""Scenarios from Python: the shipped files load, bad ones raise InputError naming the field."""

import json

import numpy as np
import pytest

import sage_harness as sh


def test_a_shipped_scenario_loads_with_its_robots_as_arrays(source_dir):
    s = sh.load_scenario(str(source_dir / "scenarios" / "doorway.json"))
    assert s.name == "doorway"
    assert s.layout == "doorway"
    assert s.num_robots == 2
    assert s.starts.shape == (2, 2) and s.starts.dtype == np.float64
    np.testing.assert_array_equal(s.starts, [[-7.0, 2.0], [7.0, 2.0]])
    np.testing.assert_array_equal(s.goals, [[7.0, -2.0], [-7.0, -2.0]])
    np.testing.assert_allclose(s.start_yaws, [0.0, np.pi])
    assert s.robot_names == ["r0", "r1"]


def test_dicts_round_trip_and_build_the_same_mjcf(source_dir):
    s = sh.load_scenario(str(source_dir / "scenarios" / "crossing.json"))
    d = sh.scenario_to_dict(s)
    again = sh.scenario_from_dict(d)
    assert again.to_json() == s.to_json()
    xml = sh.build_mjcf(again)
    assert "<mujoco" in xml and xml.endswith("</mujoco>\n") and xml == sh.build_mjcf(s)


def test_bad_scenarios_raise_input_error_naming_file_and_field(source_dir, tmp_path):
    d = json.loads((source_dir / "scenarios" / "doorway.json").read_text())
    d["robots"][1]["start"] = [7.0, "two"]
    with pytest.raises(sh.InputError, match=r"^mine\.json: robots\[1\]\.start"):
        sh.scenario_from_dict(d, "mine.json")
    assert issubclass(sh.InputError, ValueError)

    d["robots"][1]["start"] = [7.0, float("nan")]
    with pytest.raises(sh.InputError, match=r"^<dict>: .*NaN"):
        sh.scenario_from_dict(d)

    with pytest.raises(sh.InputError, match="no-such.json"):
        sh.load_scenario(str(tmp_path / "no-such.json"))
    with pytest.raises(sh.InputError, match=r"^x: "):
        sh.parse_scenario("{not json", "x")
