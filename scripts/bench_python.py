#!/usr/bin/env python3
"""Steps per second of the Python environment (odometry on), one env on one
core and the vector env on every core.

    pip install ./python
    scripts/bench_python.py [--scene FILE] [--steps N] [--envs N]

Prints the median of five timed runs of N steps each (after one warm-up
run), for `DriftEnv` on one core (a child process with RAYON_NUM_THREADS=1,
so that its sweep runs on one thread) and for `DriftVectorEnv` on every core
(steps of all its envs per second), and their ratio.
"""

import argparse
import os
import statistics
import subprocess
import sys
import time

import numpy as np

import drbench

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--scene", default="scenes/poles_platforms_dense_vs_trees.yaml")
ap.add_argument("--steps", type=int, default=200)
ap.add_argument("--envs", type=int, default=2)
ap.add_argument("--single-only", action="store_true", help=argparse.SUPPRESS)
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


if args.single_only:
    env = drbench.DriftEnv(args.scene)
    print(timed(lambda: env.reset(seed=0), lambda: env.step(np.array([0.0])), 1))
    sys.exit()
child = [sys.executable, __file__, "--scene", args.scene, "--steps", str(args.steps), "--single-only"]
one = float(subprocess.run(child, env={**os.environ, "RAYON_NUM_THREADS": "1"}, capture_output=True, text=True, check=True).stdout)
vec = drbench.DriftVectorEnv(args.scene, args.envs)
many = timed(lambda: vec.reset(seed=0), lambda: vec.step(np.zeros((args.envs, 1))), args.envs)
print(f"DriftEnv: {one:.0f} steps/s; DriftVectorEnv x{args.envs}: {many:.0f} steps/s ({many / one:.2f}x)")
