#!/usr/bin/env python3
"""A peer odometry on drbench's sweeps: KISS-ICP beside the built-in odometry.

Usage:
    pip install kiss-icp            # 1.3; brings numpy
    drbench run SCENES --agents vc --save-scans --out RUN_DIR
    scripts/peer_kiss_icp.py RUN_DIR [--agent vc] [--max-frames N]

For every episode of RUN_DIR with a `kitti/` export it runs KISS-ICP (its
default configuration: deskew on, 100 m range, 1 m voxels) on the sweeps as
fired, ground kept, with each point's time in the sweep from its azimuth
(KISS-ICP's KITTI convention, which is also drbench's firing order), and
prints, in the first sweep's frame, both odometries' APE in the ground plane
(mean over frames, as drbench's `ape_xy_m`), their end errors along the
direction of travel, to its left and in height (in the true end pose's
frame, as `drbench study`), and the distance KISS-ICP believes it travelled against the truth (a stuck
odometry shows as a ratio near 0). Not part of the Rust test suite.
"""

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np


def kitti_poses(path):
    """poses.txt: one 3x4 [R | t] per line, as 4x4 matrices."""
    rows = np.loadtxt(path, ndmin=2)
    out = np.tile(np.eye(4), (len(rows), 1, 1))
    out[:, :3, :4] = rows.reshape(-1, 3, 4)
    return out


def tum_poses(path):
    """A TUM file (t x y z qx qy qz qw) as 4x4 matrices."""
    poses = []
    for line in Path(path).read_text().split("\n"):
        if not line.strip():
            continue
        _, x, y, z, qx, qy, qz, qw = map(float, line.split())
        r = np.array(
            [
                [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
                [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
                [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
            ]
        )
        m = np.eye(4)
        m[:3, :3], m[:3, 3] = r, (x, y, z)
        poses.append(m)
    return np.array(poses)


def kiss_icp_poses(velodyne, max_frames, drop_below=None, voxel_size=None, keep_below=0.0, points_per_voxel=None):
    from kiss_icp.config import load_config
    from kiss_icp.kiss_icp import KissICP

    config = load_config(None)
    if voxel_size:
        config.mapping.voxel_size = voxel_size
    if points_per_voxel:
        config.mapping.max_points_per_voxel = points_per_voxel
    odometry = KissICP(config)
    poses = []
    for k, path in enumerate(sorted(velodyne.glob("*.bin"))):
        if max_frames and k >= max_frames:
            break
        points = np.fromfile(path, dtype=np.float32).reshape(-1, 4)[:, :3].astype(np.float64)
        if drop_below is not None:
            # Keep a seeded fraction of the points below (the experiment on
            # how much ground KISS-ICP tolerates).
            keep = np.random.default_rng(k).random(len(points)) < keep_below
            points = points[(points[:, 2] >= drop_below) | keep]
        times = 0.5 * (-np.arctan2(points[:, 1], points[:, 0]) / math.pi + 1.0)
        odometry.register_frame(points, times)
        poses.append(odometry.last_pose.copy())
    return np.array(poses)


def exported_episodes(run_dir, agent=None):
    """The episode directories of a run with a kitti/ export, by name (only
    `agent`'s if given); exits with a message if there is none."""
    episodes = sorted(p.parent.parent for p in Path(run_dir).glob("*/*/kitti/poses.txt"))
    if agent:
        episodes = [e for e in episodes if e.name.startswith(agent + "-seed")]
    if not episodes:
        sys.exit(f"{run_dir}: no episode with a kitti/ export (run with --save-scans)")
    return episodes


def errors(truth, estimate):
    """APE in the ground plane, the end error along the direction of travel
    and to its left (in the true end pose's frame) and in height, and the
    path length ratio."""
    n = min(len(truth), len(estimate))
    d = truth[:n, :3, 3] - estimate[:n, :3, 3]
    ape_xy = float(np.mean(np.hypot(d[:, 0], d[:, 1])))
    along, left, up = -(truth[n - 1, :3, :3].T @ d[-1])
    steps = lambda p: np.linalg.norm(np.diff(p[:n, :3, 3], axis=0), axis=1).sum()
    return ape_xy, float(along), float(left), float(up), float(steps(estimate) / max(steps(truth), 1e-9))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--agent", default=None, help="only this agent's episodes")
    parser.add_argument("--max-frames", type=int, default=0, help="only the first N sweeps of each episode")
    parser.add_argument(
        "--drop-below",
        type=float,
        default=None,
        help="an experiment, not the peer: drop points lower than this z in the sensor frame (m), e.g. -1.45 "
        "removes the ground (the sensor is 1.75 m up)",
    )
    parser.add_argument(
        "--keep-below",
        type=float,
        default=0.0,
        help="with --drop-below, keep this fraction of the points below, at random (seeded per sweep) [default: 0]",
    )
    parser.add_argument(
        "--voxel-size",
        type=float,
        default=None,
        help="KISS-ICP's map voxel (m) [default: its own, max_range / 100 = 1 m]",
    )
    parser.add_argument(
        "--points-per-voxel",
        type=int,
        default=None,
        help="KISS-ICP's most points kept per map voxel (a full voxel takes no more) [default: its own, 20]",
    )
    parser.add_argument("--json", type=Path, default=None, help="also write every episode's figures to this file")
    parser.add_argument(
        "--save-poses",
        action="store_true",
        help="also write KISS-ICP's poses beside the truth, as kitti/kiss_icp_poses.txt (KITTI format, the first "
        "sweep's frame), for evo",
    )
    args = parser.parse_args()
    episodes = exported_episodes(args.run_dir, args.agent)
    print(
        "| episode | APE xy drbench (m) | KISS-ICP | end along drbench (m) | KISS-ICP | end lateral drbench (m) "
        "| KISS-ICP | end height drbench (m) | KISS-ICP | KISS-ICP path / true path |"
    )
    print("|---|" + "---:|" * 9)
    rows = []
    for ep in episodes:
        truth = kitti_poses(ep / "kitti" / "poses.txt")
        gt_world, ours_world = tum_poses(ep / "groundtruth.tum"), tum_poses(ep / "odometry.tum")
        # Ours in the first sweep's frame, as the KITTI poses are.
        first = np.linalg.inv(gt_world[0])
        ours = np.array([first @ p for p in ours_world])
        peer = kiss_icp_poses(
            ep / "kitti" / "velodyne",
            args.max_frames,
            args.drop_below,
            args.voxel_size,
            args.keep_below,
            args.points_per_voxel,
        )
        if args.save_poses:
            rows_3x4 = [" ".join(f"{v:.9e}" for v in p[:3, :4].reshape(-1)) for p in peer]
            (ep / "kitti" / "kiss_icp_poses.txt").write_text("\n".join(rows_3x4) + "\n")
        o, k = errors(truth, ours[: len(peer)]), errors(truth, peer)
        name = f"{ep.parent.name}/{ep.name}"
        pairs = " | ".join(f"{a:+.3f} | {b:+.3f}" for a, b in zip(o[1:4], k[1:4]))
        print(f"| {name} | {o[0]:.3f} | {k[0]:.3f} | {pairs} | {k[4]:.2f} |")
        distance = float(np.linalg.norm(np.diff(truth[:, :3, 3], axis=0), axis=1).sum())
        rows.append({"scene": ep.parent.name, "episode": ep.name, "distance_m": distance, "drbench": o, "kiss_icp": k})
    # Per scene, means over its episodes: the end error in percent of the
    # distance (the KITTI-style figure) and the path ratio.
    print("\n| scene | episodes | end error drbench (% of distance) | KISS-ICP | path ratio drbench | KISS-ICP |")
    print("|---|---:|---:|---:|---:|---:|")
    for scene in sorted({r["scene"] for r in rows}):
        mine = [r for r in rows if r["scene"] == scene]
        end = lambda r, who: 100 * math.sqrt(sum(v * v for v in r[who][1:4])) / r["distance_m"]
        mean = lambda f: sum(map(f, mine)) / len(mine)
        print(
            f"| {scene} | {len(mine)} | {mean(lambda r: end(r, 'drbench')):.2f} | {mean(lambda r: end(r, 'kiss_icp')):.2f} "
            f"| {mean(lambda r: r['drbench'][4]):.2f} | {mean(lambda r: r['kiss_icp'][4]):.2f} |"
        )
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
