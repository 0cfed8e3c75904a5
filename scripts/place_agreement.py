#!/usr/bin/env python3
"""Is a dataset's ceiling a property of the place? Two datasets of the same
scenes and seeds, B driven at offsets shifted a little from A's (e.g.
`--offsets=-4.9,-2.4,0.1,2.6,5.1` against the default -5,-2.5,0,2.5,5), are
compared station by station, their offsets matched in sorted order.

`drbench dataset-stats` takes two disjoint halves of one dataset's seeds
(alternately, in sorted order) and counts how often they order a station's
pairs and triplets of offsets alike: the ceiling. Here the same is counted
between a half of A and the other half of B (A's even seeds against B's odd
ones, and A's odd against B's even; the seeds are disjoint because a seed's
noise draws are keyed by the seed, not the place, and would be shared). If
the labels' order were a smooth function of the place, the shifted drives
would agree with A as often as A agrees with itself. Where they agree less,
part of the ceiling is an order no ranker of places a few centimetres apart
can see. Also printed: the correlation of the pairs' label differences
between the datasets, corrected for the halves' noise (cov(A_even, B_odd)
over sqrt(cov(A_even, A_odd) cov(B_even, B_odd)), 1 for a smooth label).
Intervals (95%) resample stretches of 10 stations within each scene, as
`drbench explain` does. Reads the manifests alone.

    scripts/place_agreement.py A B [--label drift_m]
"""
import argparse
import collections
import itertools
import json
import math
import os
import random


def halves(path, label):
    """{(scene, station): ([even-seed means], [odd-seed means])}, offsets in sorted order."""
    with open(os.path.join(path, "manifest.json")) as f:
        samples = json.load(f)["samples"]
    seeds = sorted({s["seed"] for s in samples})
    half = {seed: i % 2 for i, seed in enumerate(seeds)}
    sums = collections.defaultdict(lambda: [[0.0, 0], [0.0, 0]])
    for s in samples:
        cell = sums[(s["scene"], s["station"], s["offset_m"])][half[s["seed"]]]
        cell[0] += s[label]
        cell[1] += 1
    stations = collections.defaultdict(dict)
    for (scene, station, offset), (even, odd) in sums.items():
        if even[1] and odd[1]:
            stations[(scene, station)][offset] = (even[0] / even[1], odd[0] / odd[1])
    return {k: ([v[o][0] for o in sorted(v)], [v[o][1] for o in sorted(v)]) for k, v in stations.items()}


def agreement(x, y):
    """(pairs agreeing, pairs, triplets agreeing, triplets) of two label lists."""
    n = len(x)
    pairs = [(i, j) for i, j in itertools.combinations(range(n), 2) if x[i] != x[j] and y[i] != y[j]]
    p = sum((x[i] < x[j]) == (y[i] < y[j]) for i, j in pairs)
    order = lambda v, t: sorted(t, key=lambda i: v[i])  # noqa: E731
    trips = list(itertools.combinations(range(n), 3))
    t = sum(order(x, c) == order(y, c) for c in trips)
    return p, len(pairs), t, len(trips)


def differences(v):
    return [v[i] - v[j] for i, j in itertools.combinations(range(len(v)), 2)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--label", default="drift_m", help="the manifest's label field (drift_m, drift_rate)")
    ap.add_argument("--stretch", type=int, default=10, help="stations per resampled stretch")
    ap.add_argument("--resamples", type=int, default=2000)
    args = ap.parse_args()
    a, b = halves(args.a, args.label), halves(args.b, args.label)
    keys = sorted(k for k in a if k in b and len(a[k][0]) == len(b[k][0]) >= 3)
    if not keys:
        raise SystemExit(f"{args.a}, {args.b}: no station with the same number (>= 3) of offsets in both")
    print(f"{len(keys)} stations in both (A {len(a)}, B {len(b)})")

    # Per station: counts [within A, within B, across] x (pairs agree, pairs, triplets agree, triplets),
    # and the products that make the covariances of the pairs' differences.
    rows = {}
    for k in keys:
        (ae, ao), (be, bo) = a[k], b[k]
        within_a, within_b = agreement(ae, ao), agreement(be, bo)
        across = [u + v for u, v in zip(agreement(ae, bo), agreement(ao, be))]
        dae, dao, dbe, dbo = map(differences, (ae, ao, be, bo))
        cov = (
            sum(x * y for x, y in zip(dae, dao)),
            sum(x * y for x, y in zip(dbe, dbo)),
            sum(x * y for x, y in zip(dae, dbo)) / 2 + sum(x * y for x, y in zip(dao, dbe)) / 2,
        )
        rows[k] = (within_a, within_b, across, cov)

    def figures(ks):
        tot = [[0] * 4 for _ in range(3)]
        cov = [0.0] * 3
        for k in ks:
            for t, c in zip(tot, rows[k][:3]):
                for i in range(4):
                    t[i] += c[i]
            for i in range(3):
                cov[i] += rows[k][3][i]
        share = [(t[0] / t[1], t[2] / t[3]) for t in tot]
        r = cov[2] / math.sqrt(cov[0] * cov[1]) if cov[0] > 0 and cov[1] > 0 else float("nan")
        return share, r

    def interval(ks):
        by_scene = collections.defaultdict(list)
        for k in ks:
            by_scene[k[0]].append(k)
        stretches = {s: [v[i : i + args.stretch] for i in range(0, len(v), args.stretch)] for s, v in by_scene.items()}
        rng = random.Random(0)
        draws = []
        for _ in range(args.resamples):
            pick = [k for v in stretches.values() for _ in v for k in rng.choice(v)]
            share, r = figures(pick)
            within = (share[0][0] + share[1][0]) / 2
            draws.append((share[2][0] - within, share[2][1] - (share[0][1] + share[1][1]) / 2, r))
        out = []
        for i in range(3):
            v = sorted(d[i] for d in draws)
            out.append((v[int(0.025 * len(v))], v[int(0.975 * len(v)) - 1]))
        return out

    print("pairs / triplets; across minus the mean of the two withins, and the corrected correlation, with 95% intervals")
    groups = [("all", keys)] + [(s, [k for k in keys if k[0] == s]) for s in sorted({k[0] for k in keys})]
    for name, ks in groups:
        (wa, wb, ac), r = figures(ks)
        (lp, hp), (lt, ht), (lr, hr) = interval(ks)
        dp, dt = ac[0] - (wa[0] + wb[0]) / 2, ac[1] - (wa[1] + wb[1]) / 2
        print(
            f"{name:32s} within A {wa[0]:.3f} / {wa[1]:.3f}  within B {wb[0]:.3f} / {wb[1]:.3f}  "
            f"across {ac[0]:.3f} / {ac[1]:.3f}  minus {dp:+.3f} [{lp:+.3f}, {hp:+.3f}] / {dt:+.3f} [{lt:+.3f}, {ht:+.3f}]  "
            f"r {r:.2f} [{lr:.2f}, {hr:.2f}]"
        )


if __name__ == "__main__":
    main()
