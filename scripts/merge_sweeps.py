#!/usr/bin/env python3
"""Merges the KITTI exports of the same drive by several sensors into one, a
sweep's points the union of theirs: e.g. four VLP-16s whose beams are
shifted by 0, 0.5, 1 and 1.5 deg make one 64-beam sensor at 0.5 deg.

Usage:
    scripts/merge_sweeps.py OUT_EPISODE EPISODE [EPISODE ...]

Each EPISODE is an episode directory of `drbench run --save-scans`
(groundtruth.tum, odometry.tum, kitti/); they must be the same drive (the
same poses.txt, checked), as they are when only the sensor differs and the
agent steers by the truth (vc). OUT_EPISODE gets the first one's poses and
trajectories and the merged velodyne/ sweeps, so that
`scripts/peer_kiss_icp.py` reads it as it reads a run. An experiment's tool,
not part of the Rust test suite.
"""

import shutil
import sys
from pathlib import Path

import numpy as np


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, sources = Path(sys.argv[1]), [Path(s) for s in sys.argv[2:]]
    poses = (sources[0] / "kitti/poses.txt").read_text()
    for s in sources[1:]:
        if (s / "kitti/poses.txt").read_text() != poses:
            sys.exit(f"{s}: not the same drive as {sources[0]} (kitti/poses.txt differs)")
    (out / "kitti/velodyne").mkdir(parents=True, exist_ok=True)
    for name in ("groundtruth.tum", "odometry.tum"):
        shutil.copy(sources[0] / name, out / name)
    for name in ("poses.txt", "times.txt", "calib.txt"):
        shutil.copy(sources[0] / "kitti" / name, out / "kitti" / name)
    for sweep in sorted((sources[0] / "kitti/velodyne").glob("*.bin")):
        parts = [np.fromfile(s / "kitti/velodyne" / sweep.name, dtype=np.float32) for s in sources]
        np.concatenate(parts).tofile(out / "kitti/velodyne" / sweep.name)


if __name__ == "__main__":
    main()
