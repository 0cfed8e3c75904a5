#!/usr/bin/env python3
"""Writes a dataset manifest with only the first K seeds of another (and,
with --scene, only one scene's samples), so that `drbench dataset-stats` can
show how a label's split-half agreement grows with the seeds (the images are
not copied: dataset-stats reads the manifest alone).

    scripts/subset_seeds.py DATA K OUT [--scene NAME] && drbench dataset-stats OUT
"""
import json
import os
import sys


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
    args = sys.argv[1:]
    scene = None
    if "--scene" in args:
        i = args.index("--scene")
        scene = args[i + 1]
        del args[i : i + 2]
    if len(args) != 3:
        sys.exit(__doc__)
    src, k, out = args[0], int(args[1]), args[2]
    with open(os.path.join(src, "manifest.json")) as f:
        cut = subset(json.load(f), k, scene)
    write(cut, out)
    seeds = sorted({s["seed"] for s in cut["samples"]})
    print(f"{len(cut['samples'])} samples of seeds {seeds} -> {out}/manifest.json")
