#!/usr/bin/env python3
"""A run's KITTI exports as one KITTI-odometry dataset, so that KITTI tools
read it as they read KITTI.

Usage:
    drbench run SCENES --agents vc --seeds 3 --save-scans --out RUN
    scripts/kitti_sequences.py RUN OUT [--agent vc] [--copy]

Writes, one sequence per episode (in the order of their names):

    OUT/sequences/NN/velodyne/NNNNNN.bin   the sweeps (links to RUN's files; --copy copies them)
    OUT/sequences/NN/calib.txt, times.txt  as the episode's export
    OUT/sequences/NN/poses.txt             the truth, as the episode's export
    OUT/poses/NN.txt                       the same truth, where KITTI keeps it
    OUT/sequences.txt                      which episode each sequence is

The poses are the lidar's own (calib.txt's Tr is the identity), in the first
sweep's frame. KITTI loaders that correct KITTI's own scans (KISS-ICP's
kitti dataloader turns every point up by 0.205 deg, a
calibration fix of the HDL-64 recordings) should be told not to, or fed
with a generic loader: drbench's sweeps need no correction. docs/peer-odometry.md
says how to score an odometry on them with evo.
"""

import argparse
import shutil
import sys
from pathlib import Path

from peer_kiss_icp import exported_episodes


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("out_dir", type=Path)
    ap.add_argument("--agent", default=None, help="only this agent's episodes")
    ap.add_argument("--copy", action="store_true", help="copy the sweeps instead of linking them")
    args = ap.parse_args()
    episodes = exported_episodes(args.run_dir, args.agent)
    if len(episodes) > 100:
        sys.exit(f"{args.run_dir}: {len(episodes)} episodes; KITTI numbers sequences 00-99")
    if (args.out_dir / "sequences").exists():
        sys.exit(f"{args.out_dir}/sequences exists: give a new directory")
    (args.out_dir / "poses").mkdir(parents=True)
    index = []
    for n, ep in enumerate(episodes):
        src, seq = ep / "kitti", args.out_dir / "sequences" / f"{n:02d}"
        (seq / "velodyne").mkdir(parents=True)
        for sweep in sorted((src / "velodyne").glob("*.bin")):
            target = seq / "velodyne" / sweep.name
            if args.copy:
                shutil.copyfile(sweep, target)
            else:
                target.symlink_to(sweep.resolve())
        for name in ("calib.txt", "times.txt", "poses.txt"):
            shutil.copyfile(src / name, seq / name)
        shutil.copyfile(src / "poses.txt", args.out_dir / "poses" / f"{n:02d}.txt")
        index.append(f"{n:02d} {ep.parent.name}/{ep.name}")
    (args.out_dir / "sequences.txt").write_text("\n".join(index) + "\n")
    print(f"{len(episodes)} sequences in {args.out_dir}")


if __name__ == "__main__":
    main()
