"""The log readers: an episode's files as DataFrames and arrays that agree with each other, with
plain numpy where pandas is absent, and the plotting example's PNG."""

import subprocess
import sys

import matplotlib.image
import numpy as np
import pytest

import sage_harness as sh
import sage_harness.logs as logs_module


@pytest.fixture
def episode(tmp_path, one_robot, example):
    out = tmp_path / "episode"
    result = sh.run_episode(one_robot, example.goal_seeking_planner, str(out), seed=5)
    return out, result


def test_the_logs_read_back_and_agree(episode):
    out, result = episode
    logs = sh.read_episode(out)
    assert logs.summary["robots"] == result["robots"]
    ticks = len(logs.log.t)
    assert ticks > 100 and logs.log.robots.shape == (ticks, 1, len(logs.log.robot_fields))
    assert logs.log.t[1] - logs.log.t[0] == pytest.approx(0.02)
    assert len(logs.robots) == ticks  # one robot: a row per tick
    np.testing.assert_allclose(logs.robots["x"].to_numpy(), logs.log.robot("x")[:, 0], atol=1e-4)
    assert logs.robots["reached"].iloc[-1] == 1
    assert logs.log.header["routes"][0][0] == [-7.0, -7.0]
    assert logs.log.entities.shape == (ticks, 0, 3)
    assert list(logs.events.columns) == [] or "kind" in logs.events.columns


def test_without_pandas_the_readers_return_numpy(episode, monkeypatch):
    out, _ = episode
    monkeypatch.setattr(logs_module, "_pandas", None)
    logs = sh.read_episode(out)
    assert isinstance(logs.robots, np.ndarray) and "goal_distance" in logs.robots.dtype.names
    np.testing.assert_allclose(logs.robots["x"], logs.log.robot("x")[:, 0], atol=1e-4)
    assert isinstance(logs.events, list)


def test_the_plotting_example_writes_a_picture(episode, source_dir, tmp_path):
    out, _ = episode
    png = tmp_path / "episode.png"
    subprocess.run([sys.executable, str(source_dir / "examples" / "plot_episode.py"), str(out),
                    str(png)], check=True, capture_output=True)
    image = matplotlib.image.imread(png)
    assert image.shape[0] > 400 and image.shape[1] > 800
    assert image[..., :3].std() > 0.05, "not a blank picture"
