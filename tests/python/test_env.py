"""The gymnasium-style environment: reset and step return the conventional tuples, the robots
reach their goals under a Python policy, and an episode stepped from Python is the same episode
as the one run_episode runs with the same planner."""

import json

import numpy as np
import pytest

import sage_harness as sh


def test_reset_and_step_follow_gymnasiums_conventions(tmp_path, one_robot, example):
    env = sh.Env(one_robot, tmp_path / "env")
    obs, info = env.reset(seed=3)
    assert isinstance(obs, dict) and isinstance(info, dict)
    assert obs["robots"]["position"].shape == (1, 2)
    assert info["time"] == 0.0 and info["out_dir"].endswith("episode_0000")
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(example.goal_seeking_planner(obs, 0))
        assert isinstance(reward, float)
        assert isinstance(terminated, bool) and isinstance(truncated, bool)
        total += reward
        steps += 1
        if terminated or truncated:
            break
        assert info["time"] == pytest.approx(0.4 * steps)
    assert terminated and not truncated
    assert info["robots"][0]["outcome"] == "success"
    # The rewards add up to the distance the robot closed: 14 sqrt(2) m less what is left.
    left = info["robots"][0]["final_goal_distance"]
    assert total == pytest.approx(14.0 * np.sqrt(2.0) - left, abs=1e-9)
    with pytest.raises(sh.InputError, match="ended"):
        env.step(example.goal_seeking_planner(obs, 0))


def test_a_stepped_episode_is_the_episode_run_episode_runs(tmp_path, one_robot, example):
    seeds = []

    def planner(observation, seed):
        seeds.append(seed)
        return example.goal_seeking_planner(observation, seed)

    direct = sh.run_episode(one_robot, planner, str(tmp_path / "direct"), seed=11)
    env = sh.Env(one_robot, tmp_path / "env")
    obs, _ = env.reset(seed=11)
    done = False
    while not done:
        obs, _, terminated, truncated, info = env.step(example.goal_seeking_planner(obs, 0))
        done = terminated or truncated
    assert info["robots"] == direct["robots"]
    assert info["plans"] == direct["plans"]
    direct_log = (tmp_path / "direct" / "robots.csv").read_text()
    assert (tmp_path / "env" / "episode_0000" / "robots.csv").read_text() == direct_log


def test_reset_mid_episode_starts_a_new_one_and_bad_plans_are_refused(tmp_path, one_robot):
    env = sh.Env(one_robot, tmp_path / "env")
    env.reset()
    with pytest.raises(sh.InputError, match=r"^plan: expected shape \(1, 12, 2\)"):
        env.step(np.zeros((12, 2)))
    obs, _, _, _, _ = env.step(np.tile([0.3, 0.3], (1, 12, 1)))
    obs, info = env.reset()  # abandons the first episode
    assert info["out_dir"].endswith("episode_0001") and obs["time"] == 0.0
    env.close()
    first = json.loads((tmp_path / "env" / "episode_0000" / "summary.json").read_text())
    assert first["status"] == "failed" and "ended by the caller" in first["failure"]
    with pytest.raises(sh.InputError, match="reset"):
        sh.Env(one_robot, tmp_path / "other").step(np.zeros((1, 12, 2)))
