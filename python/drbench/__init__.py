"""drbench from Python: drift-aware navigation as a Gymnasium environment.

    import gymnasium as gym
    import drbench

    env = gym.make("drbench/Drift-v0", scene="scenes/alternating_sides.yaml")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

`DriftEnv` is one environment, `DriftVectorEnv` N of them stepped on Rust
threads; `load_scene`, `World`, `Odometry` and `run_episode` are the
NumPy-level API (docs/python.md).
"""

import json as _json

import gymnasium as _gym

from . import _drbench
from ._drbench import Odometry, World, load_scene
from .env import DriftEnv
from .vector import DriftVectorEnv

__version__ = _drbench.__version__
__all__ = ["DriftEnv", "DriftVectorEnv", "Odometry", "World", "load_scene", "run_episode"]


def run_episode(scene, agent, seed=0, exact_phase=False):
    """Runs one whole episode of `scene` with `agent` and returns its metrics.

    `agent` is a built-in agent's name ("vc", "ladfn", "ours", ...) or a
    callable taking a dict of the ego's state (time, speed, s, d,
    heading_error, v_des, lane_d) and returning (acceleration m/s^2,
    steering rad). The seed is a repeat drive, as in `drbench run`, so the
    metrics are those `drbench run` writes to metrics.json for the same
    scene, agent and seed.
    """
    return _json.loads(_drbench.run_episode(str(scene), agent, seed, exact_phase))


_gym.register(id="drbench/Drift-v0", entry_point="drbench.env:DriftEnv")
