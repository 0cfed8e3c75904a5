"""The Python package against its promises: Gymnasium's checker, determinism,
the vector env against single envs, metrics equal to `drbench run`'s, and
bad input. Run by .ci/run (pytest, in a venv it makes)."""

import json
import os
import subprocess
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import drbench

ROOT = Path(__file__).resolve().parents[2]
SCENE = str(ROOT / "tests/scenes/short_poles.yaml")
BIN = os.environ.get("DRBENCH_BIN", str(ROOT / "target/release/drbench"))


def drive(env, seed, steps, action):
    obs, _ = env.reset(seed=seed)
    frames = [obs]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(action)
        frames.append(obs)
        if terminated or truncated:
            break
    return frames, info


def test_the_gymnasium_checker_passes_on_every_action_kind():
    for action in ("offset", "offset-planner", "control"):
        check_env(drbench.DriftEnv(SCENE, action=action), skip_render_check=True)
    check_env(drbench.DriftEnv(SCENE, points=True), skip_render_check=True)


def test_gym_make_builds_the_registered_env():
    env = gym.make("drbench/Drift-v0", scene=SCENE)
    obs, info = env.reset(seed=3)
    assert obs["range_image"].shape == (16, 1800) and obs["range_image"].dtype == np.float32
    assert set(info) >= {"ape_xy_m", "drl_m", "collisions", "start_phase_m"}


def test_the_same_seed_gives_the_same_bytes():
    env = drbench.DriftEnv(SCENE, points=True)
    a, _ = drive(env, 5, 15, np.array([0.5]))
    b, _ = drive(drbench.DriftEnv(SCENE, points=True), 5, 15, np.array([0.5]))
    for x, y in zip(a, b):
        for k in x:
            assert x[k].tobytes() == y[k].tobytes(), k
    # Another seed is another repeat drive.
    c, _ = drive(env, 6, 1, np.array([0.5]))
    assert c[0]["range_image"].tobytes() != a[0]["range_image"].tobytes()


def test_the_vector_env_steps_as_its_single_envs_do():
    n, steps = 3, 12
    vec = drbench.DriftVectorEnv(SCENE, n)
    actions = np.array([[-1.0], [0.0], [2.0]])
    obs, _ = vec.reset(seed=10)
    stacked = [obs]
    for _ in range(steps):
        obs, rewards, terminated, truncated, infos = vec.step(actions)
        stacked.append(obs)
    for i in range(n):
        single, _ = drive(drbench.DriftEnv(SCENE), 10 + i, steps, actions[i])
        for t, o in enumerate(single):
            assert o["range_image"].tobytes() == stacked[t]["range_image"][i].tobytes(), (i, t)
            assert o["ego"].tobytes() == stacked[t]["ego"][i].tobytes(), (i, t)


def test_the_vector_env_autoresets_on_the_step_after_an_end():
    vec = drbench.DriftVectorEnv(SCENE, 2, action="control")
    vec.reset(seed=0)
    # Full brake from standing: the car never moves, so the time limit ends it.
    done_at = None
    for t in range(2000):
        _, rewards, terminated, truncated, infos = vec.step(np.array([[-1.0, 0.0], [-1.0, 0.0]]))
        if done_at is not None:
            assert not terminated.any() and not truncated.any() and (rewards == 0).all()
            assert (infos["frame"] == 0).all()
            break
        if (terminated | truncated).any():
            done_at = t
    assert done_at is not None


def test_episode_metrics_equal_those_of_drbench_run(tmp_path):
    if not Path(BIN).is_file():
        pytest.skip(f"{BIN}: build the binary first (cargo build --release)")
    subprocess.run([BIN, "run", SCENE, "--agents", "vc", "--seeds", "2", "--out", str(tmp_path)], check=True, capture_output=True)
    for seed in (0, 1):
        run = json.loads((tmp_path / f"short_poles/vc-seed{seed}/metrics.json").read_text())
        assert drbench.run_episode(SCENE, "vc", seed=seed) == run
    # A Python agent drives too; a Stanley-like lane keeper finishes the run.
    def keep_lane(obs):
        steer = 0.3 * (obs["lane_d"] - obs["d"]) + obs["heading_error"]
        return (0.7 * (obs["v_des"] - obs["speed"]), max(-0.6, min(0.6, steer)))

    m = drbench.run_episode(SCENE, keep_lane, seed=0)
    assert m["agent"] == "python" and m["frames"] > 10


def test_the_env_reward_adds_up_to_the_error_and_its_info_matches_the_metrics():
    env = drbench.DriftEnv(SCENE, drl_weight=0.0)
    env.reset(seed=2)
    total = 0.0
    for _ in range(40):
        _, reward, terminated, truncated, info = env.step(np.array([-1.75]))
        total += reward
        if terminated or truncated:
            break
    # Minus the growth of the error: the sum is minus the error now (it starts at 0).
    assert abs(total + info["error_xy_m"]) < 1e-9
    m = env.metrics()
    assert abs(m["ape_xy_m"]["mean"] - info["ape_xy_m"]) < 1e-3


def test_bad_scenes_raise_value_error_naming_the_file_and_field(tmp_path):
    with pytest.raises(ValueError, match="missing.yaml"):
        drbench.DriftEnv(str(tmp_path / "missing.yaml"))
    bad = tmp_path / "bad.yaml"
    bad.write_text(Path(SCENE).read_text().replace("width: 14", "width: .nan"))
    with pytest.raises(ValueError, match=r"(?s)bad.yaml.*road.width"):
        drbench.DriftEnv(str(bad))
    with pytest.raises(ValueError, match="bad.yaml"):
        drbench.load_scene(str(bad))
    with pytest.raises(ValueError, match="action"):
        drbench.DriftEnv(SCENE, action="teleport")


def test_bad_actions_raise_and_leave_the_env_usable():
    env = drbench.DriftEnv(SCENE)
    env.reset(seed=0)
    before, *_ = env.step(np.array([0.0]))
    for bad in (np.array([np.nan]), np.array([100.0]), np.array([0.0, 1.0]), np.zeros((1, 1))):
        with pytest.raises(ValueError):
            env.step(bad)
    after, *_ = env.step(np.array([0.0]))
    # The same as a run that never saw the bad actions.
    ref = drbench.DriftEnv(SCENE)
    ref.reset(seed=0)
    ref.step(np.array([0.0]))
    expected, *_ = ref.step(np.array([0.0]))
    assert after["ego"].tobytes() == expected["ego"].tobytes()
    with pytest.raises(ValueError, match="reset"):
        drbench.DriftEnv(SCENE).step(np.array([0.0]))
    vec = drbench.DriftVectorEnv(SCENE, 2)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match=r"actions\[1\]"):
        vec.step(np.array([[0.0], [np.inf]]))


def test_the_numpy_api_steps_a_world_and_runs_the_odometry_on_arrays():
    facts = drbench.load_scene(SCENE)
    assert facts["name"] == "short_poles" and facts["sweep_shape"] == (16, 1800)
    world = drbench.World(SCENE, seed=0)
    odo = drbench.Odometry()
    sweep = world.sweep()
    times = sweep["column_time"].astype(np.float64) / 0.1
    pose = odo.register(sweep["points"].astype(np.float64), times)
    assert np.allclose(pose, np.eye(4))
    for _ in range(20):
        sweep = world.step(1.0, 0.0)
        pose = odo.register(sweep["points"].astype(np.float64), sweep["column_time"].astype(np.float64) / 0.1)
    ego = world.ego()
    # The odometry followed the car forward, within a few centimetres.
    assert ego["speed"] > 1.0 and abs(pose[0, 3] - (ego["x"] - drbench.World(SCENE, seed=0).ego()["x"])) < 0.1
    with pytest.raises(ValueError, match="times"):
        odo.register(sweep["points"].astype(np.float64), np.full(1800, 2.0))
