#!/usr/bin/env python3
"""How a SAGE checkpoint's plans depend on the direction of travel (docs/EMBODIED.md).

One robot alone on an open floor, its local goal 4.8 m ahead, its history a straight drive at
--speed; the scene turned to each heading in turn. A rotation-equivariant planner gives the same
numbers at every heading. Prints, per heading, the mean speed of the samples, their speed along
the goal direction, and the chosen sample's speed and kinematic energy J_kin (lateral slip and
yaw rate beyond the limits), averaged over --seeds plans.

  PYTHONPATH=build/python python3 scripts/direction_probe.py --frame world
"""

import argparse
import sys

import numpy as np


def observation(theta, speed):
    u = np.array([np.cos(theta), np.sin(theta)])
    history = np.array([u * speed * 0.4 * (k - 7) for k in range(8)])
    profile = {"name": "sim", "d_safe": 0.5, "v_max": 3.0, "d_goal": 0.5, "v_lat_max": 0.15,
               "omega_max": 1.2, "personal_radius": 1.2, "w_r2r": 1.5}
    return {"time": 10.0, "profile": profile,
            "robots": {"position": history[7][None], "velocity": (u * speed)[None],
                       "heading": np.array([theta]), "goal": (u * 10.0)[None],
                       "local_goal": (u * 4.8)[None], "geometry": np.array([[0.6, 0.5]]),
                       "history": history[None], "history_valid": np.ones((1, 8), bool),
                       "current_plan": np.full((1, 12, 2), np.nan)}}


def fail(message):
    print(f"direction_probe: {message}", file=sys.stderr)
    sys.exit(2)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--checkpoint", default="checkpoints/sage_sim_controlled.ckpt")
    parser.add_argument("--frame", choices=["world", "goal"], default="world")
    parser.add_argument("--unguided", action="store_true")
    parser.add_argument("--speed", type=float, default=0.6, help="history speed (m/s)")
    parser.add_argument("--seeds", type=int, default=5)
    args = parser.parse_args()
    if not (np.isfinite(args.speed) and 0.0 <= args.speed <= 3.0):
        fail("--speed: must be in [0, 3] m/s")
    if not 1 <= args.seeds <= 1000:
        fail("--seeds: must be in [1, 1000]")
    from sage_harness import InputError
    from sage_harness.sage import SagePlanner
    try:
        planner = SagePlanner(args.checkpoint, samples=20, guided=not args.unguided,
                              frame=args.frame)
    except InputError as e:
        fail(e)
    print(f"{args.checkpoint}, frame {args.frame}, {'unguided' if args.unguided else 'guided'}, "
          f"history at {args.speed} m/s, {args.seeds} plans of 20 samples per heading")
    print("heading (deg) | mean speed | along goal | chosen speed | chosen J_kin")
    for degrees in range(0, 360, 45):
        theta = np.deg2rad(degrees)
        u = np.array([np.cos(theta), np.sin(theta)])
        speed, along, chosen, kin = [], [], [], []
        for seed in range(args.seeds):
            out = planner.plan(observation(theta, args.speed), seed)
            samples = np.asarray(out["samples"])[:, 0]  # [S, 12, 2] m/s
            c = int(out["chosen"])
            speed.append(np.linalg.norm(samples, axis=-1).mean())
            along.append((samples @ u).mean())
            chosen.append(np.linalg.norm(samples[c], axis=-1).mean())
            kin.append(np.asarray(out["energy_terms"]["kin"])[c])
        print(f"{degrees:13d} | {np.mean(speed):10.2f} | {np.mean(along):10.2f} | "
              f"{np.mean(chosen):12.2f} | {np.mean(kin):12.2f}")


if __name__ == "__main__":
    main()
