#!/usr/bin/env python3
"""Steps per second of the Python environment (odometry on), one env on one
core and the vector env on every core.

    pip install ./python
    scripts/bench_python.py [--scene FILE] [--steps N] [--envs N]

Prints the median of five timed runs of N steps each (after one warm-up
run), for `DriftEnv` and for `DriftVectorEnv` (steps of all its envs per
second). RAYON_NUM_THREADS=1 pins the single env's sweep to one core.
"""

import argparse
import statistics
import time

import numpy as np

import drbench

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--scene", default="scenes/poles_platforms_dense_vs_trees.yaml")
ap.add_argument("--steps", type=int, default=200)
ap.add_argument("--envs", type=int, default=2)
args = ap.parse_args()


def timed(reset, step, per_step):
    reset()
    for _ in range(args.steps):
        step()
    rates = []
    for _ in range(5):
        reset()
        t = time.perf_counter()
        for _ in range(args.steps):
            step()
        rates.append(per_step * args.steps / (time.perf_counter() - t))
    return statistics.median(rates)


env = drbench.DriftEnv(args.scene)
one = timed(lambda: env.reset(seed=0), lambda: env.step(np.array([0.0])), 1)
vec = drbench.DriftVectorEnv(args.scene, args.envs)
many = timed(lambda: vec.reset(seed=0), lambda: vec.step(np.zeros((args.envs, 1))), args.envs)
print(f"DriftEnv: {one:.0f} steps/s; DriftVectorEnv x{args.envs}: {many:.0f} steps/s ({many / one:.2f}x)")
