"""`DriftEnv`: one drbench episode as a `gymnasium.Env`."""

import json

import gymnasium as gym
import numpy as np

from . import _drbench

#: Reward weight of the extra distance driven, per metre (the DRL term).
DEFAULT_DRL_WEIGHT = 0.01


def spaces_of(core, points):
    """The observation and action spaces of a Rust environment."""
    rings, columns = core.sweep_shape()
    obs = {
        "range_image": gym.spaces.Box(0.0, 1.0, shape=(16, 1800), dtype=np.float32),
        "ego": gym.spaces.Box(
            low=np.array([0.0, -np.inf, -np.pi], dtype=np.float32),
            high=np.array([np.inf, np.inf, np.pi], dtype=np.float32),
            dtype=np.float32,
        ),
    }
    if points:
        obs["points"] = gym.spaces.Box(-np.inf, np.inf, shape=(rings, columns, 3), dtype=np.float32)
    low, high = core.action_bounds()
    action = gym.spaces.Box(np.array(low), np.array(high), dtype=np.float64)
    return gym.spaces.Dict(obs), action


class DriftEnv(gym.Env):
    """Drive a drbench scene while its LOAM-style odometry runs on the simulated VLP-16.

    Parameters:
        scene: a scene file (YAML); a missing or invalid one raises ValueError
            naming the file and the field.
        action: "offset" (default): a lateral offset target (m, + left of the
            road's centre line) that Stanley tracks; "offset-planner": the same,
            tracked by the built-in CEM-MPC planner; "control": raw
            (acceleration m/s^2, steering rad). Bounds are in `action_space`.
        drl_weight: the reward's weight of the extra distance driven (per m,
            default 0.01).
        points: also observe the sweep's points (rings x columns x 3, the
            sensor frame, 0 where no return).
        exact_phase: every seed drives the scene's exact start instead of a
            repeat drive (as `drbench run --exact-phase`).

    Observation: a dict of `range_image` (16 x 1800 float32, the ranker's
    layout: 1 - range / 45 m, floored at 0, and 0 where no return), `ego` (speed m/s, lateral
    offset m, heading error rad) and, with `points`, `points`.

    Reward per step: minus the growth of the odometry's ground-plane error
    over the step (m), minus `drl_weight` times the distance driven beyond
    the distance covered along the road (m). Terminated on a collision or a
    road departure; truncated when the run length is covered or the time
    limit reached. `info`: `ape_xy_m` (mean ground-plane APE so far, as
    metrics.json's), `error_xy_m`, `drl_m`, `progress_m`, `collisions`,
    `road_departures`, `frame`, `start_phase_m`.
    """

    metadata = {"render_modes": []}

    def __init__(self, scene, action="offset", drl_weight=DEFAULT_DRL_WEIGHT, points=False, exact_phase=False):
        super().__init__()
        self._core = _drbench.Env(str(scene), action, float(drl_weight), bool(points), bool(exact_phase))
        self.observation_space, self.action_space = spaces_of(self._core, points)
        self._seed = None

    def reset(self, *, seed=None, options=None):
        """Starts an episode: with `seed`, that seed's repeat drive; without,
        the seed after the last one (0 at first)."""
        super().reset(seed=seed)
        if seed is None:
            seed = 0 if self._seed is None else self._seed + 1
        if not 0 <= int(seed) < 2**63:
            raise ValueError(f"seed: {seed} is not in [0, 2^63)")
        self._seed = int(seed)
        return self._core.reset(self._seed)

    def step(self, action):
        """One control period (the sweep's 0.1 s). A bad action (wrong shape,
        NaN, out of bounds) raises ValueError and changes nothing."""
        a = np.asarray(action, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(f"action: expected shape {self.action_space.shape}, got {a.shape}")
        return self._core.step(np.ascontiguousarray(a))

    def metrics(self, agent="python"):
        """Ends the episode and returns its metrics as `drbench run` writes
        them to metrics.json (None before the first reset)."""
        text = self._core.finish(agent)
        return None if text is None else json.loads(text)
