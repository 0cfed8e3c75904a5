"""`DriftVectorEnv`: N drbench environments stepped on Rust threads."""

import gymnasium as gym
import numpy as np
from gymnasium.vector.utils import batch_space

from . import _drbench
from .env import DEFAULT_DRL_WEIGHT, spaces_of


class DriftVectorEnv(gym.vector.VectorEnv):
    """`num_envs` copies of `DriftEnv` of one scene, stepped in parallel in
    Rust with the GIL released; observations come back as stacked NumPy
    arrays (num_envs first), built once in Rust and handed over without a
    copy per element. Autoreset follows Gymnasium's next-step mode: the
    step after an environment's episode ends resets it (with the seed after
    its last) and returns its first observation, reward 0, neither
    terminated nor truncated. The arguments are `DriftEnv`'s.
    """

    metadata = {"autoreset_mode": gym.vector.AutoresetMode.NEXT_STEP}

    def __init__(self, scene, num_envs, action="offset", drl_weight=DEFAULT_DRL_WEIGHT, points=False, exact_phase=False):
        super().__init__()
        self._core = _drbench.VecEnv(str(scene), int(num_envs), action, float(drl_weight), bool(points), bool(exact_phase))
        one = _drbench.Env(str(scene), action, float(drl_weight), bool(points), bool(exact_phase))
        self.single_observation_space, self.single_action_space = spaces_of(one, points)
        self.num_envs = int(num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)

    def reset(self, *, seed=None, options=None):
        """Resets every environment: `seed` an int (environment i gets seed + i),
        a list of one seed each, or None (0, 1, ...)."""
        if seed is None:
            seeds = list(range(self.num_envs))
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = [int(s) for s in seed]
        obs, infos = self._core.reset(seeds)
        return obs, _stack(infos)

    def step(self, actions):
        a = np.ascontiguousarray(np.asarray(actions, dtype=np.float64))
        if a.shape != self.action_space.shape:
            raise ValueError(f"actions: expected shape {self.action_space.shape}, got {a.shape}")
        obs, rewards, terminated, truncated, infos = self._core.step(a)
        return obs, rewards, terminated, truncated, _stack(infos)


def _stack(infos):
    """Gymnasium's vector info: a dict of arrays, one entry per environment."""
    return {k: np.array([i[k] for i in infos]) for k in infos[0]} if infos else {}
