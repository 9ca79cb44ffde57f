#!/usr/bin/env python3
"""A planner written in Python, run in the harness's closed loop (sage_harness.run_episode).

Each robot heads for its local goal (the route point the harness gives it, so it follows the
route round walls) at a cruise speed, slows down for its final goal, and turns away from any
pedestrian, rider, vehicle or other robot that comes within 1.5 m ahead of it. Deliberately simple: it shows
the observation and the plan a Python planner works with, not a good planner.

  PYTHONPATH=build/python /usr/bin/python3 examples/goal_seeking_planner.py \\
      scenarios/open.json runs/python_planner [--video runs/python_planner/episode.mp4]
"""

import argparse

import numpy as np

import sage_harness as sh

STEPS, DT = 12, 0.4  # the plan horizon: 12 steps of 0.4 s


def goal_seeking_planner(observation, seed, cruise=0.8, avoid_range=1.5):
    """observation: dict of numpy arrays (see help(sage_harness.run_episode)); returns [N_r, 12, 2]."""
    robots, entities = observation["robots"], observation["entities"]
    d_goal = observation["profile"]["d_goal"]
    plan = np.zeros((len(robots["position"]), STEPS, 2))
    for j, (p, local, goal) in enumerate(zip(robots["position"], robots["local_goal"],
                                             robots["goal"])):
        for t in range(STEPS):
            to_goal = local - p
            distance = np.linalg.norm(to_goal)
            if np.linalg.norm(goal - p) < 0.5 * d_goal or distance < 1e-6:
                break  # at the goal: stand (the rest of the plan stays zero)
            # Slow down over the last metre to the final goal, not for intermediate route points.
            speed = cruise * min(1.0, np.linalg.norm(goal - p))
            v = speed * to_goal / distance
            others = np.delete(robots["position"], j, axis=0)
            for q in np.concatenate([entities["position"], others]):
                away = p - q
                gap = np.linalg.norm(away)
                if 1e-6 < gap < avoid_range and np.dot(v, -away) > 0:  # ahead and close
                    v = v + speed * (avoid_range - gap) / avoid_range * away / gap
            plan[j, t] = v
            p = p + DT * v
    return plan


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario")
    parser.add_argument("out_dir")
    parser.add_argument("--video", default="", help="write an MP4 of the episode here")
    parser.add_argument("--duration", type=float, default=None)
    args = parser.parse_args()
    scenario = sh.load_scenario(args.scenario)
    result = sh.run_episode(scenario, goal_seeking_planner, args.out_dir, video=args.video,
                            duration=args.duration, name="goal_seeking_planner")
    print(f"{scenario}: {result['sim_time']:.1f} s simulated in {result['wall_seconds']:.1f} s, "
          f"{result['plans']} plans; logs in {result['out_dir']}")
    for j, robot in enumerate(result["robots"]):
        print(f"robot {j}: {robot['outcome']} (goal reached: {robot['reached']}, "
              f"at-fault contacts: {robot['at_fault']['total']})")


if __name__ == "__main__":
    main()
