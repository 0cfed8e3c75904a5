#!/usr/bin/env python3
"""A rival to the CNN ranker on hand-made features: is what the CNN misses
in its input, or in its learning?

Each image becomes a grid of counts of its points in the vehicle's frame:
forward distance x lateral distance, each side apart, low (0.5-2.5 m above
the flat ground at the car) and high (above 2.5 m), log(1 + count); points
lower than 0.5 m are taken for ground. A learner maps the grid to the
rank of the image's offset among its station's offsets, by the mean over
the seeds of their drift (from -1/2, least, to +1/2); every training
image is also seen mirrored (sides swapped), as the CNN's training sees
it. Three learners: ridge regression (linear in the counts), boosted
stumps (scikit-learn's HistGradientBoostingRegressor with trees of one
split: additive in the cells, as the CNN's sector head is in its pixels)
and boosted trees of the default depth (which also combine cells). Each test
image is then scored as `drbench explain` scores a model: every pair and
triplet of offsets of its (scene, station, seed), against the mean label
over the seeds; pairs whose labels tie are left out, a triplet counts if
its whole order is right (a tie of two predictions counts as wrong, where
`explain` counts a share: the two print the same figures to about 0.002). With `--ranks-out DIR` the ranks of each test
image are written for `drbench explain TEST --against-ranks FILE`, which
scores them beside the CNN on the same items, with intervals. With
`--ahead-m M` each image's grid is the mean of its drive's grids from the
station to M m further on: an oracle that sees the stretch the label is
measured over, to tell how much one scan at the station leaves out. With
`--scenes 5,10,20` it trains on the first K training scenes for each K: a
learning curve in the number of scenes.

    pip install numpy scikit-learn
    scripts/feature_rival.py TRAIN_DATA TEST_DATA [TEST_DATA ...] [--image-seeds N] [--label-seeds K] [--ahead-m M] [--scenes K,...] [--ranks-out DIR]

Reads the datasets' manifest.json and images.bin (`drbench dataset`). No
interval here: `drbench explain --against-ranks` gives it.
"""
import collections
import itertools
import json
import math
import os
import sys

import numpy as np

ROWS, COLUMNS = 16, 1800
MOUNT_HEIGHT_M = 1.75  # sim/src/sensor.rs, the VLP-16's mount
X_EDGES = [-45.0, -20.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0, 30.0, 45.0]
Y_EDGES = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 13.0, 16.0, 20.0, 30.0, 45.0]
LOW_M, HIGH_M = 0.5, 2.5

elevation = np.radians(15.0 - 2.0 * np.arange(ROWS))[:, None]
azimuth = (((np.arange(COLUMNS) + 0.5) / COLUMNS) * 2.0 - 1.0) * math.pi


def grids(data):
    """The feature grid of every image of a dataset, [images, features]."""
    images = np.memmap(os.path.join(data, "images.bin"), dtype="<u2", mode="r").reshape(-1, ROWS, COLUMNS)
    nx, ny = len(X_EDGES) - 1, len(Y_EDGES) - 1
    out = np.zeros((len(images), 2, 2, nx, ny), dtype=np.float32)  # side (left, right), height, x, y
    for start in range(0, len(images), 256):
        v = images[start:start + 256].astype(np.float32) / 65535.0
        r = 45.0 * (1.0 - v)
        flat = r * np.cos(elevation)
        x = flat * np.cos(azimuth)
        y = -flat * np.sin(azimuth)  # left positive (range_image.rs: phi = -atan2(y, x))
        z = r * np.sin(elevation) + MOUNT_HEIGHT_M
        hit = (v > 0) & (z >= LOW_M)
        for k in range(len(v)):
            h = hit[k]
            xs, ys, zs = x[k][h], y[k][h], z[k][h]
            side = (ys < 0).astype(int)
            high = (zs >= HIGH_M).astype(int)
            ix = np.clip(np.searchsorted(X_EDGES, xs) - 1, 0, nx - 1)
            iy = np.clip(np.searchsorted(Y_EDGES, np.abs(ys)) - 1, 0, ny - 1)
            np.add.at(out[start + k], (side, high, ix, iy), 1.0)
    return np.log1p(out)


def ahead(samples, features, metres):
    """Each image's features averaged with those of the same drive's images
    up to `metres` further along the road: what the drive will see over the
    label's stretch, which one scan at the station may not show."""
    drives = collections.defaultdict(list)
    for i, s in enumerate(samples):
        drives[(s["scene"], s["offset_m"], s["seed"])].append(i)
    out = np.empty_like(features)
    for images in drives.values():
        images.sort(key=lambda i: samples[i]["s_m"])
        along = np.array([samples[i]["s_m"] for i in images])
        cumulative = np.cumsum(np.concatenate([np.zeros((1,) + features.shape[1:]), features[images]]), axis=0)
        for k, i in enumerate(images):
            end = int(np.searchsorted(along, along[k] + metres, side="left"))
            out[i] = (cumulative[end] - cumulative[k]) / (end - k)
    return out


def mirrored(features):
    return features[:, ::-1]


def labelled(data, label_seeds=None):
    """Samples, each image's target (its offset's rank at its station by the
    mean label over the seeds below `label_seeds`, or all), and the mean
    labels per (scene, station, offset)."""
    with open(os.path.join(data, "manifest.json")) as f:
        samples = json.load(f)["samples"]
    by_offset = collections.defaultdict(list)
    for s in samples:
        if label_seeds is None or s["seed"] < label_seeds:
            by_offset[(s["scene"], s["station"], s["offset_m"])].append(s["drift_m"])
    mean = {k: sum(v) / len(v) for k, v in by_offset.items()}
    station = collections.defaultdict(list)
    for (scene, st, offset), m in mean.items():
        station[(scene, st)].append((m, offset))
    # The target is the offset's rank among its station's offsets, from -1/2
    # (least drift) to +1/2: what a ranking needs, and blind to the few labels
    # of metres where the odometry lost itself, which would rule a squared loss.
    rank = {}
    for (scene, st), offsets in station.items():
        for k, (_, offset) in enumerate(sorted(offsets)):
            rank[(scene, st, offset)] = k / (len(offsets) - 1) - 0.5 if len(offsets) > 1 else 0.0
    rel = np.array([rank.get((s["scene"], s["station"], s["offset_m"]), math.nan) for s in samples], dtype=np.float64)
    return samples, rel, mean


def score(samples, mean, predicted_drift):
    """Pairs and triplets of each (scene, station, seed), against the mean labels."""
    groups = collections.defaultdict(dict)
    for s, p in zip(samples, predicted_drift):
        groups[(s["scene"], s["station"], s["seed"])][s["offset_m"]] = p
    per_scene = collections.defaultdict(lambda: [0, 0, 0, 0])
    for (scene, st, _), keys in groups.items():
        label = {o: mean[(scene, st, o)] for o in keys}
        t = per_scene[scene]
        for a, b in itertools.combinations(sorted(keys), 2):
            if label[a] == label[b]:
                continue
            t[0] += (keys[a] < keys[b]) == (label[a] < label[b])
            t[1] += 1
        for trio in itertools.combinations(sorted(keys), 3):
            t[2] += sorted(trio, key=keys.get) == sorted(trio, key=label.get)
            t[3] += 1
    return per_scene


def report(name, per_scene):
    total = [sum(t[i] for t in per_scene.values()) for i in range(4)]
    print(f"  {name:<8} pairs {total[0] / total[1]:.3f}, triplets {total[2] / total[3]:.3f}"
          f"  ({' '.join(f'{s} {t[0] / t[1]:.3f}/{t[2] / t[3]:.3f}' for s, t in sorted(per_scene.items()))})")


def learners(x, y):
    from sklearn.ensemble import HistGradientBoostingRegressor
    from sklearn.linear_model import Ridge

    return {
        "ridge": Ridge(alpha=10.0).fit(x, y),
        "stumps": HistGradientBoostingRegressor(max_depth=1, max_iter=600, learning_rate=0.05, random_state=0).fit(x, y),
        "trees": HistGradientBoostingRegressor(max_iter=300, learning_rate=0.05, random_state=0).fit(x, y),
    }


def main():
    import argparse

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("train")
    ap.add_argument("test", nargs="+")
    ap.add_argument("--image-seeds", type=int, help="train on the images of the seeds below N only")
    ap.add_argument("--label-seeds", type=int, help="training labels: the mean over the seeds below K only")
    ap.add_argument("--ahead-m", type=float, help="features averaged over the drive's images up to M m ahead")
    ap.add_argument("--scenes", help="a learning curve: train on the first K training scenes (by name), for each K of a list")
    ap.add_argument("--ranks-out", help="write DIR/<test>_<learner>.ranks for `drbench explain --against-ranks`")
    args = ap.parse_args()

    def features(data, samples):
        g = grids(data)
        return ahead(samples, g, args.ahead_m) if args.ahead_m else g

    samples, rel, _ = labelled(args.train, args.label_seeds)
    g = features(args.train, samples)
    keep = np.array([args.image_seeds is None or s["seed"] < args.image_seeds for s in samples]) & np.isfinite(rel)
    samples, rel, g = [s for s, k in zip(samples, keep) if k], rel[keep], g[keep]
    tests = []
    for test in args.test:
        t_samples, _, mean = labelled(test)
        tests.append((test, t_samples, mean, features(test, t_samples).reshape(len(t_samples), -1)))
    names = sorted({s["scene"] for s in samples})
    counts = [int(k) for k in args.scenes.split(",")] if args.scenes else [len(names)]
    for k in counts:
        chosen = set(names[:k])
        use = np.array([s["scene"] in chosen for s in samples])
        x = np.concatenate([g[use], mirrored(g[use])]).reshape(2 * int(use.sum()), -1)
        y = np.concatenate([rel[use], rel[use]])
        fitted = learners(x, y)
        print(f"trained on {args.train}, {len(chosen)} scenes: {int(use.sum())} images (and their mirror images), {x.shape[1]} features")
        for test, t_samples, mean, t in tests:
            print(f"{test}: {len(t_samples)} images")
            for name, learner in fitted.items():
                predicted = learner.predict(t)
                report(name, score(t_samples, mean, predicted))
                if args.ranks_out:
                    os.makedirs(args.ranks_out, exist_ok=True)
                    suffix = f"_{k}scenes" if args.scenes else ""
                    path = os.path.join(args.ranks_out, f"{os.path.basename(os.path.normpath(test))}_{name}{suffix}.ranks")
                    with open(path, "w") as f:
                        f.writelines(f"{-float(p)!r}\n" for p in predicted)  # higher rank, less drift predicted


if __name__ == "__main__":
    main()
