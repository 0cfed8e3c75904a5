#!/usr/bin/env python3
"""Does the drift label lean to one side? Mirror augmentation (drbench train)
assumes that the mirrored scene at the negated offset drifts as the original
does. If the sensor or the odometry had a handedness (the VLP-16 spins one
way; the columns' times and the deskew follow it), the offsets further left
would drift less (or more) than their mirror images across scenes whose
layouts are drawn mirror-symmetrically, as `drbench scenes generate` draws
them. Counted: over every pair of offsets at a station (mean label over the
seeds, pairs whose labels differ), the share where the more-left offset
drifts less; 0.5 for no lean. Printed for the scenes named by --static and
for the others (traffic drives on one side of the road, so those scenes
are not mirror-symmetric), with a 95% bootstrap interval over scenes.
Over all scenes this is `drbench dataset-stats`'s baseline "left drifts
less" on pairs (the same count: 0.561 on T12, 0.518 on TRAIN5 by both);
the script adds the split and the interval.

    scripts/left_lean.py DATASET [--static a,b,c]

Reads the manifest alone; standard library only.
"""
import argparse
import collections
import json
import random


def pair_counts(manifest):
    """Per scene: (pairs where the more-left offset drifts less, pairs)."""
    labels = collections.defaultdict(lambda: collections.defaultdict(list))
    for s in manifest["samples"]:
        labels[(s["scene"], s["station"])][s["offset_m"]].append(s["drift_m"])
    counts = collections.defaultdict(lambda: [0, 0])
    for (scene, _), by_offset in labels.items():
        mean = {o: sum(v) / len(v) for o, v in by_offset.items()}
        offsets = sorted(mean)
        for i, right in enumerate(offsets):
            for left in offsets[i + 1:]:
                if mean[left] != mean[right]:
                    counts[scene][0] += mean[left] < mean[right]
                    counts[scene][1] += 1
    return counts


def report(name, counts):
    scenes = sorted(counts)
    if not scenes:
        return
    share = lambda picked: sum(counts[s][0] for s in picked) / sum(counts[s][1] for s in picked)
    rng = random.Random(0)
    boots = sorted(share([rng.choice(scenes) for _ in scenes]) for _ in range(2000))
    print(f"{name}: {len(scenes)} scenes, the more-left offset drifts less in {share(scenes):.3f} "
          f"of pairs [{boots[50]:.3f}, {boots[1949]:.3f}]")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dataset")
    ap.add_argument("--static", default="", help="comma-separated scenes without traffic")
    args = ap.parse_args()
    counts = pair_counts(json.load(open(f"{args.dataset}/manifest.json")))
    static = set(filter(None, args.static.split(",")))
    report("scenes named static", {k: v for k, v in counts.items() if k in static})
    report("the other scenes", {k: v for k, v in counts.items() if k not in static})


if __name__ == "__main__":
    main()
