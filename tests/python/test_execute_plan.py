"""Executing a plan from Python: the feasibility report as numpy arrays, equal to the command
line's plan-file run, and bad plans refused before anything is written."""

import json
import subprocess
import threading
import time

import numpy as np
import pytest

import sage_harness as sh

PLAN = "tests/fuzz/corpus/plan_file/two_robots.json"


@pytest.fixture
def scenario_file(source_dir, tmp_path):
    """The open example's two robots alone (no entities), as a file both runs read."""
    d = json.loads((source_dir / "scenarios" / "open.json").read_text())
    d["entities"] = []
    path = tmp_path / "two_robots.json"
    path.write_text(json.dumps(d))
    return path


def plan_array(source_dir):
    plan = json.loads((source_dir / PLAN).read_text())
    return np.array([r["velocities"] for r in plan["robots"]], dtype=np.float64)


def test_execute_plan_equals_the_command_lines_plan_file_run(source_dir, binary_dir, tmp_path,
                                                             scenario_file):
    cli_out = tmp_path / "cli"
    subprocess.run(
        [str(binary_dir / "tools" / "sage_run"), "--scenario", str(scenario_file),
         "--plan-file", str(source_dir / PLAN), "--duration", "6", "--out", str(cli_out)],
        check=True, capture_output=True)
    summary = json.loads((cli_out / "summary.json").read_text())

    scenario = sh.load_scenario(str(scenario_file))
    report = sh.execute_plan(scenario, plan_array(source_dir), str(tmp_path / "py"), duration=6.0)

    assert report["planned"]["speed"].shape == (2, 12)
    assert report["executed"]["position"].shape == (2, 12, 2)
    assert report["time"].shape == (12,)
    np.testing.assert_allclose(report["time"], 0.4 * np.arange(1, 13), atol=1e-9)
    for j, check in enumerate(summary["plan_check"]):
        for side in ("planned", "executed"):
            for key in ("speed", "lateral", "yaw_rate"):
                expected = [step[side][key] for step in check["steps"]]
                np.testing.assert_array_equal(report[side][key][j], expected, err_msg=side + key)
            np.testing.assert_array_equal(report[side]["position"][j],
                                          [step[side]["position"] for step in check["steps"]])
        np.testing.assert_array_equal(report["position_error"][j],
                                      [step["position_error"] for step in check["steps"]])
        assert report["planned_violations"][j] == check["planned_violations"]
        assert report["executed_violations"][j] == check["executed_violations"]
    assert report["robots"] == summary["robots"]
    # Robot 0's plan turns 90 degrees in one step: infeasible as planned, and the tracker lags.
    assert not report["planned_violations"][0]["feasible"]
    assert report["position_error"][0].max() > 0.1
    for name in ("log.jsonl", "events.jsonl", "summary.json", "scene.xml"):
        assert (tmp_path / "py" / name).is_file()


@pytest.mark.parametrize("bad, message", [
    (np.zeros((2, 12)), r"^velocities: expected shape \(2, 12, 2\) .* got \(2, 12\)"),
    (np.zeros((1, 12, 2)), r"^velocities: expected shape \(2, 12, 2\)"),
    (np.zeros((2, 11, 2)), r"got \(2, 11, 2\)"),
])
def test_a_plan_of_the_wrong_shape_is_refused_and_nothing_is_written(scenario_file, tmp_path, bad,
                                                                      message):
    scenario = sh.load_scenario(str(scenario_file))
    with pytest.raises(sh.InputError, match=message):
        sh.execute_plan(scenario, bad, str(tmp_path / "out"))
    assert not (tmp_path / "out").exists()


def test_non_finite_velocities_and_durations_are_refused(source_dir, tmp_path, scenario_file):
    scenario = sh.load_scenario(str(scenario_file))
    velocities = plan_array(source_dir)
    velocities[1, 7, 0] = np.nan
    with pytest.raises(sh.InputError, match=r"^velocities\[1, 7, 0\]: not a finite number"):
        sh.execute_plan(scenario, velocities, str(tmp_path / "out"))
    with pytest.raises(sh.InputError, match=r"^duration: "):
        sh.execute_plan(scenario, plan_array(source_dir), str(tmp_path / "out"), duration=-1.0)
    with pytest.raises((sh.InputError, TypeError)):
        sh.execute_plan(scenario, "fast", str(tmp_path / "out"))
    assert not (tmp_path / "out").exists()


def test_the_gil_is_released_while_the_episode_runs(source_dir, tmp_path, scenario_file):
    scenario = sh.load_scenario(str(scenario_file))
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    counter = threading.Thread(target=count)
    counter.start()
    start = time.monotonic()
    sh.execute_plan(scenario, plan_array(source_dir), str(tmp_path / "out"), duration=6.0)
    end = time.monotonic()
    done.set()
    counter.join()
    during = [t for t in ticks if start < t < end]
    # With the GIL held the counter could not run at all during the call.
    assert len(during) >= 3, (len(during), end - start)
