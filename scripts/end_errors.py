#!/usr/bin/env python3
"""Signed end errors of every episode of a drbench run directory.

Reads <run>/<scene>/<agent>-seed<k>/{groundtruth,odometry}.tum and prints, per
episode, the odometry's end error in the frame of the true end pose: along the
direction of travel, to its left and up (m), and the pitch error (mrad,
positive = nose down, REP 103). Standard library only.

    python3 scripts/end_errors.py results/benchmark [--agent vc]
"""
import argparse
import math
import pathlib


def read_tum(path):
    rows = []
    for line in path.read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            rows.append([float(v) for v in line.split()])
    return rows


def rotate_inverse(q, v):
    """v rotated by the inverse of the unit quaternion q = (x, y, z, w)."""
    x, y, z, w = q
    x, y, z = -x, -y, -z
    # v' = q v q*, with the conjugate's vector part.
    tx = 2 * (y * v[2] - z * v[1])
    ty = 2 * (z * v[0] - x * v[2])
    tz = 2 * (x * v[1] - y * v[0])
    return (
        v[0] + w * tx + (y * tz - z * ty),
        v[1] + w * ty + (z * tx - x * tz),
        v[2] + w * tz + (x * ty - y * tx),
    )


def pitch(q):
    x, y, z, w = q
    return math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--agent", default=None)
    args = ap.parse_args()
    print("scene,agent,seed,distance_m,along_m,lateral_m,height_m,pitch_error_mrad")
    for gt in sorted(pathlib.Path(args.run).glob("*/*-seed*/groundtruth.tum")):
        ep = gt.parent
        agent, seed = ep.name.rsplit("-seed", 1)
        if args.agent and agent != args.agent:
            continue
        truth, est = read_tum(gt), read_tum(ep / "odometry.tum")
        t, e = truth[-1], est[-1]
        d = rotate_inverse(t[4:8], [e[i] - t[i] for i in (1, 2, 3)])
        dist = sum(math.dist(a[1:4], b[1:4]) for a, b in zip(truth, truth[1:]))
        dp = (pitch(e[4:8]) - pitch(t[4:8])) * 1e3
        print(f"{ep.parent.name},{agent},{seed},{dist:.1f},{d[0]:+.3f},{d[1]:+.3f},{d[2]:+.3f},{dp:+.3f}")


if __name__ == "__main__":
    main()
