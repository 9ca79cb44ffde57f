"""A planner written in Python drives the closed loop: it sees the observation the C++ planners
see, its robots reach their goals, the episode writes the usual logs and video, and its errors
come back to the caller."""

import json

import numpy as np
import pytest

import sage_harness as sh


def test_the_example_planner_reaches_the_goal_and_the_episode_is_logged(tmp_path, one_robot,
                                                                        example):
    seen = []

    def planner(observation, seed):
        seen.append((observation, seed))
        return example.goal_seeking_planner(observation, seed)

    result = sh.run_episode(one_robot, planner, str(tmp_path / "out"), seed=7)
    assert not result["failed"], result["failure"]
    assert result["robots"][0]["outcome"] == "success"
    assert result["plans"] == len(seen) > 10
    for name in ("scene.xml", "log.jsonl", "robots.csv", "plans.jsonl", "summary.json"):
        assert (tmp_path / "out" / name).stat().st_size > 0, name
    assert (tmp_path / "out" / "events.jsonl").exists()  # empty: no contact, no violation
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["robots"] == result["robots"]

    first, _ = seen[0]
    assert first["time"] == 0.0
    robots = first["robots"]
    np.testing.assert_array_equal(robots["position"], [[-7.0, -7.0]])
    assert robots["history"].shape == (1, 8, 2) and robots["history_valid"].dtype == bool
    assert robots["current_plan"].shape == (1, 12, 2) and np.isnan(robots["current_plan"]).all()
    np.testing.assert_array_equal(robots["goal"], [[7.0, 7.0]])
    assert first["entities"]["history"].shape == (0, 8, 2)
    assert first["obstacles"]["center"].shape[0] >= 4  # the arena's walls
    assert first["profile"]["d_goal"] == 0.5
    later, _ = seen[5]
    assert not np.isnan(later["robots"]["current_plan"]).any()
    assert len({seed for _, seed in seen}) == len(seen), "every plan has its own seed"


def test_a_planner_that_raises_ends_the_episode_and_the_error_comes_back(tmp_path, one_robot):
    calls = []

    def planner(observation, seed):
        calls.append(seed)
        if len(calls) == 3:
            raise RuntimeError("boom at the third plan")
        return np.tile([0.5, 0.5], (1, 12, 1))

    with pytest.raises(RuntimeError, match="boom at the third plan"):
        sh.run_episode(one_robot, planner, str(tmp_path / "out"))
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["status"] == "failed" and "boom" in summary["failure"]


def test_a_result_that_is_not_a_plan_raises_input_error(tmp_path, one_robot):
    with pytest.raises(sh.InputError, match=r"^python_planner result: expected shape \(1, 12, 2\)"):
        sh.run_episode(one_robot, lambda o, s: np.zeros((2, 12, 2)), str(tmp_path / "a"))
    with pytest.raises(sh.InputError, match=r"^python_planner result\[0, 0, 0\]: not a finite"):
        sh.run_episode(one_robot, lambda o, s: np.full((1, 12, 2), np.inf), str(tmp_path / "b"))
    with pytest.raises(sh.InputError, match="^planner: expected a callable"):
        sh.run_episode(one_robot, "social_force", str(tmp_path / "c"))
    assert not (tmp_path / "c").exists()


def test_the_episode_can_be_recorded(tmp_path, one_robot, example):
    video = tmp_path / "episode.mp4"
    result = sh.run_episode(one_robot, example.goal_seeking_planner, str(tmp_path / "out"),
                            duration=2.0, video=str(video))
    assert result["video"] == str(video)
    assert video.stat().st_size > 1000
