#!/usr/bin/env python3
"""PPO (stable-baselines3) on the offset action: LADFN's approach, a policy
that learns where to drive laterally, with Gymnasium's tools. Not run by CI.

    pip install ./python stable-baselines3
    python3 examples/python/ppo_offsets.py --steps 100000 --budget-min 30 --out ppo_offsets.zip
    python3 examples/python/ppo_offsets.py --evaluate ppo_offsets.zip --seeds 10

Training uses the training scenes only (scenes/train/, scenes/train_open/),
one scene per environment, drawn in turn; evaluation drives the five static
benchmark scenes on seeds 0..N-1 and prints each episode's APE beside vc's
on the same seed and the paired change with a bootstrap 95% interval. The
policy sees the range image min-pooled to 16 x 180 (0.1 m resolution in
range, 2 deg in azimuth) and the ego state; it picks a lateral offset target
every 10 sweeps (1 s), which Stanley tracks. Training stops at --steps
decisions or after --budget-min minutes of wall time, whichever comes first;
the learning curve (every episode's return) is the Monitor's CSV beside the
model, and its summary (mean return per tenth of the episodes) is printed.
"""

import argparse
import glob
import random

import gymnasium as gym
import numpy as np

import drbench

STATIC = [
    "scenes/alternating_sides.yaml",
    "scenes/dense_one_side.yaml",
    "scenes/poles_platforms_dense_vs_trees.yaml",
    "scenes/poles_sparse_vs_trees.yaml",
    "scenes/walls_corridor.yaml",
]
HOLD = 10  # sweeps per decision


class OffsetEvery(gym.Wrapper):
    """One decision a second: the offset is held for HOLD sweeps, rewards summed."""

    def __init__(self, env):
        super().__init__(env)
        image = gym.spaces.Box(0.0, 1.0, shape=(16, 180), dtype=np.float32)
        self.observation_space = gym.spaces.Dict({"range_image": image, "ego": env.observation_space["ego"]})

    def _pool(self, obs):
        img = obs["range_image"].reshape(16, 180, 10).max(axis=2)  # nearer returns are larger
        return {"range_image": img, "ego": obs["ego"]}

    def reset(self, **kw):
        obs, info = self.env.reset(**kw)
        return self._pool(obs), info

    def step(self, action):
        total = 0.0
        for _ in range(HOLD):
            obs, r, term, trunc, info = self.env.step(action)
            total += r
            if term or trunc:
                break
        return self._pool(obs), total, term, trunc, info


class SceneCycle(gym.Env):
    """A new training scene each episode, in a seeded random order."""

    def __init__(self, scenes, seed):
        self.envs = [OffsetEvery(drbench.DriftEnv(s, drl_weight=0.01)) for s in scenes]
        self.observation_space, self.action_space = self.envs[0].observation_space, self.envs[0].action_space
        self.rng, self.current, self.episode = random.Random(seed), self.envs[0], 0

    def reset(self, *, seed=None, options=None):
        self.current = self.rng.choice(self.envs)
        self.episode += 1
        return self.current.reset(seed=1000 + self.episode)

    def step(self, action):
        return self.current.step(action)


def evaluate(model_path, seeds):
    from stable_baselines3 import PPO

    model = PPO.load(model_path)
    changes = []
    for scene in STATIC:
        env = OffsetEvery(drbench.DriftEnv(scene))
        for seed in range(seeds):
            obs, info = env.reset(seed=seed)
            done = False
            while not done:
                action, _ = model.predict(obs, deterministic=True)
                obs, _, term, trunc, info = env.step(action)
                done = term or trunc
            vc = drbench.run_episode(scene, "vc", seed=seed)["ape_xy_m"]["mean"]
            changes.append((scene, info["ape_xy_m"], vc))
            print(f"{scene} seed {seed}: PPO {info['ape_xy_m']:.3f} m, vc {vc:.3f} m")
    # The mean over scenes of each scene's change of the means, and its bootstrap over seeds.
    by_scene = {s: [(a, b) for sc, a, b in changes if sc == s] for s in STATIC}
    change = lambda groups: 100 * np.mean([np.mean([a for a, _ in g]) / np.mean([b for _, b in g]) - 1 for g in groups])
    rng = np.random.default_rng(0)
    draws = [change([[g[i] for i in rng.integers(0, len(g), len(g))] for g in by_scene.values()]) for _ in range(10000)]
    lo, hi = np.percentile(draws, [2.5, 97.5])
    print(f"PPO against vc on the static scenes: {change(by_scene.values()):+.1f}% [{lo:+.1f}, {hi:+.1f}]")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=100_000, help="decisions to train on (each 1 s of driving)")
    ap.add_argument("--budget-min", type=float, default=None, help="stop training after this many minutes")
    ap.add_argument("--out", default="ppo_offsets.zip")
    ap.add_argument("--evaluate", default=None, help="a trained model to drive the static benchmark scenes")
    ap.add_argument("--seeds", type=int, default=10)
    args = ap.parse_args()
    if args.evaluate:
        return evaluate(args.evaluate, args.seeds)
    import time

    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.monitor import Monitor

    class Budget(BaseCallback):
        """Stops the training once its wall-time budget is spent."""

        def __init__(self, minutes):
            super().__init__()
            self.end = time.monotonic() + 60 * minutes if minutes else None

        def _on_step(self):
            return self.end is None or time.monotonic() < self.end

    scenes = sorted(glob.glob("scenes/train/*.yaml") + glob.glob("scenes/train_open/*.yaml"))
    env = Monitor(SceneCycle(scenes, seed=0), filename=args.out + ".monitor.csv")
    model = PPO("MultiInputPolicy", env, n_steps=512, batch_size=64, seed=0, verbose=0)
    start = time.monotonic()
    model.learn(total_timesteps=args.steps, callback=Budget(args.budget_min))
    model.save(args.out)
    returns = env.get_episode_rewards()
    print(f"{model.num_timesteps} decisions, {len(returns)} episodes in {(time.monotonic() - start) / 60:.1f} min")
    tenth = max(1, len(returns) // 10)
    for i in range(0, len(returns), tenth):
        block = returns[i : i + tenth]
        print(f"episodes {i + 1}-{i + len(block)}: mean return {np.mean(block):+.4f}")
    print(f"model {args.out}; learning curve (episode returns) in {args.out}.monitor.csv")


if __name__ == "__main__":
    main()
