"""A gymnasium-style environment over the harness's closed loop (gymnasium itself is not needed).

One step is one replanning period (0.4 s of simulated time, 20 control ticks, 200 physics
steps): the action is the team's plan, velocities [N_r, 12, 2] (world frame, m/s at 0.4 s
steps), of which the tracking controller executes the part up to the next planning instant.
The observation is the dict the C++ planners get (see help(sage_harness.run_episode)).
"""

import os

import numpy as np

from . import _core


class Env:
    """Closed-loop episodes of one scenario, stepped from Python.

    ``obs, info = env.reset(seed=...)`` starts an episode whose logs (as ``sage_run`` writes
    them) go to ``<out_dir>/episode_<k>`` for the k-th reset; ``obs, reward, terminated,
    truncated, info = env.step(plan)`` advances it to the next planning instant.

    reward: the team's progress over the step, the sum over robots of the decrease of their
    straight-line distance to their goals (m); contacts are not priced in it (they are in
    ``info`` at the end: the summary's robot metrics, with outcomes and at-fault contacts).
    terminated: the episode ended with every robot done by reaching its goal or by a collision;
    truncated: it ended with a robot still out of time (its time limit or the duration) or
    failed. After either, call reset. ``close()`` ends a running episode (its logs record it).
    """

    def __init__(self, scenario, out_dir, *, duration=None, video=False):
        self.scenario = scenario
        self.out_dir = str(out_dir)
        self.duration = duration
        self.video = video
        self._episode = None
        self._goals = scenario.goals
        self._resets = 0
        self._positions = None
        self._observation = None

    def reset(self, *, seed=None, options=None):
        del options  # gymnasium's signature; nothing to configure per reset
        self.close()
        folder = os.path.join(self.out_dir, f"episode_{self._resets:04d}")
        self._resets += 1
        video = os.path.join(folder, "episode.mp4") if self.video else ""
        self._episode = _core._Episode(self.scenario, folder, seed, self.duration, video)
        observation = self._episode.observation()
        if observation is None:
            raise _core.InputError(f"{folder}: the episode ended before its first plan")
        self._observation = observation
        self._positions = observation["robots"]["position"]
        return observation, {"time": observation["time"], "out_dir": folder}

    def step(self, plan):
        if self._episode is None:
            raise _core.InputError("step: call reset first")
        # The scenario's goals: a robot that is done is observed with its goal where it stands.
        goals = self._goals
        before = np.linalg.norm(goals - self._positions, axis=1)
        self._episode.step(plan)
        if not self._episode.ended:
            observation = self._episode.observation()
            self._observation = observation
            self._positions = observation["robots"]["position"]
            after = np.linalg.norm(goals - self._positions, axis=1)
            info = {"time": observation["time"]}
            return observation, float(np.sum(before - after)), False, False, info
        result = self._episode.result()
        after = np.array([r["final_goal_distance"] for r in result["robots"]])
        outcomes = [r["outcome"] for r in result["robots"]]
        truncated = result["failed"] or "timeout" in outcomes
        info = dict(result)
        info["time"] = result["sim_time"]
        # The last observation stands for the final state; the metrics in info describe it.
        return self._observation, float(np.sum(before - after)), not truncated, truncated, info

    def close(self):
        self._episode = None  # ends a running episode (joins its worker)
