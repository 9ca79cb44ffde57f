"""SAGE from Python: samples, energies and the chosen plan from an observation dict, and SAGE
driving an episode from Python exactly as sage_run --planner sage drives it."""

import json
import subprocess

import numpy as np
import pytest

import sage_harness as sh
from sage_harness.sage import SagePlanner

CHECKPOINT = "checkpoints/sage_sim_controlled.ckpt"


@pytest.fixture(scope="module")
def planner():
    from conftest import SOURCE_DIR
    return SagePlanner(str(SOURCE_DIR / CHECKPOINT), samples=6, stride=25, threads=1)


def test_a_plan_gives_samples_energies_and_the_lowest_energy_choice(tmp_path, source_dir,
                                                                    planner):
    env = sh.Env(sh.load_scenario(str(source_dir / "scenarios" / "crossing.json")), tmp_path)
    obs, _ = env.reset(seed=1)
    n_r, n_e = obs["robots"]["position"].shape[0], obs["entities"]["position"].shape[0]
    out = planner.plan(obs, seed=4)
    assert out["samples"].shape == (6, n_r, 12, 2)
    assert out["entity_samples"].shape == (6, n_e, 12, 2)
    assert out["energy"].shape == (6,) and np.isfinite(out["energy"]).all()
    assert set(out["energy_terms"]) == {"col", "soc", "kin", "goal", "obs"}
    assert out["chosen"] == int(np.argmin(out["energy"]))
    np.testing.assert_array_equal(out["plan"], out["samples"][out["chosen"]])
    np.testing.assert_array_equal(planner(obs, 4), out["plan"])  # deterministic given the seed
    assert not np.array_equal(planner(obs, 5), out["plan"])
    env.close()


def test_sage_drives_an_episode_from_python_as_sage_run_does(tmp_path, source_dir, binary_dir,
                                                            planner):
    scenario = source_dir / "scenarios" / "crossing.json"
    subprocess.run([str(binary_dir / "tools" / "sage_run"), "--scenario", str(scenario),
                    "--planner", "sage", "--checkpoint", str(source_dir / CHECKPOINT),
                    "--samples", "6", "--stride", "25", "--threads", "1", "--duration", "2",
                    "--out", str(tmp_path / "cli")], check=True, capture_output=True)
    sh.run_episode(sh.load_scenario(str(scenario)), planner, str(tmp_path / "py"), duration=2.0)
    cli = (tmp_path / "cli" / "robots.csv").read_text()
    assert (tmp_path / "py" / "robots.csv").read_text() == cli


def test_bad_observations_and_checkpoints_raise_input_error(tmp_path, planner):
    with pytest.raises(sh.InputError, match=r"^observation\.robots: missing"):
        planner.plan({"time": 0.0})
    obs = {"robots": {"history": np.zeros((1, 8, 2)), "history_valid": np.ones((1, 8), bool),
                      "position": np.zeros((1, 2)), "goal": np.zeros((2, 2))}}
    with pytest.raises(sh.InputError,
                       match=r"^observation\.robots\.goal: expected shape \(1, 2\), got \(2, 2\)"):
        planner.plan(obs)
    obs["robots"]["goal"] = np.array([[np.nan, 0.0]])
    with pytest.raises(sh.InputError, match=r"^observation\.robots\.goal: not finite"):
        planner.plan(obs)
    bad = tmp_path / "bad.ckpt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(sh.InputError, match="bad.ckpt"):
        SagePlanner(str(bad))
    with pytest.raises(sh.InputError, match="^samples: "):
        SagePlanner(str(bad), samples=0)
    with pytest.raises(sh.InputError, match=r"^frame: unknown frame 'ego' \(known: world, goal\)"):
        SagePlanner(str(bad), frame="ego")
    with pytest.raises(sh.InputError, match=r"^arrival: unknown arrival 'stop' \(known: model, through\)"):
        SagePlanner(str(bad), arrival="stop")
