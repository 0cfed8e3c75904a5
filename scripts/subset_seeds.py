#!/usr/bin/env python3
"""Writes a dataset manifest with only the first K seeds of another (and,
with --scene, only one scene's samples), so that `drbench dataset-stats` can
show how a label's split-half agreement grows with the seeds (the images are
not copied: dataset-stats reads the manifest alone).

    scripts/subset_seeds.py DATA K OUT [--scene NAME] && drbench dataset-stats OUT
"""
import json
import os


def subset(manifest, k, scene=None):
    """The manifest with the samples of its first `k` seeds (of `scene` alone if given)."""
    samples = [s for s in manifest["samples"] if scene is None or s["scene"] == scene]
    seeds = set(sorted({s["seed"] for s in samples})[:k])
    return {**manifest, "samples": [s for s in samples if s["seed"] in seeds]}


def write(manifest, out):
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "manifest.json"), "w") as f:
        json.dump(manifest, f)


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data")
    ap.add_argument("k", type=int)
    ap.add_argument("out")
    ap.add_argument("--scene")
    args = ap.parse_args()
    with open(os.path.join(args.data, "manifest.json")) as f:
        cut = subset(json.load(f), args.k, args.scene)
    write(cut, args.out)
    seeds = sorted({s["seed"] for s in cut["samples"]})
    print(f"{len(cut['samples'])} samples of seeds {seeds} -> {args.out}/manifest.json")
