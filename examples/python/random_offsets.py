#!/usr/bin/env python3
"""drbench from Python in a few lines: an agent that picks a random lateral
offset every 2 s, its drift and control cost against vc in its lane.

    pip install ./python
    python3 examples/python/random_offsets.py [SCENE] [--seeds N]
"""

import argparse

import numpy as np

import drbench

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("scene", nargs="?", default="tests/scenes/short_poles.yaml")
ap.add_argument("--seeds", type=int, default=2)
args = ap.parse_args()

env = drbench.DriftEnv(args.scene)
rng = np.random.default_rng(0)
for seed in range(args.seeds):
    obs, info = env.reset(seed=seed)
    ret, done = 0.0, False
    while not done:
        if info["frame"] % 20 == 0:  # a new target every 2 s (20 sweeps)
            target = rng.uniform(env.action_space.low, env.action_space.high)
        obs, reward, terminated, truncated, info = env.step(target)
        ret += reward
        done = terminated or truncated
    vc = drbench.run_episode(args.scene, "vc", seed=seed)
    print(
        f"seed {seed}: random offsets APE {info['ape_xy_m']:.3f} m, DRL {info['drl_m']:.1f} m, return {ret:+.3f}; "
        f"vc APE {vc['ape_xy_m']['mean']:.3f} m, DRL {vc['drl_m']:.1f} m"
    )
