#!/usr/bin/env python3
"""Predicts how a label's split-half agreement on pairs of offsets grows with
the seeds, from one dataset's per-seed labels (the drift over the stretch).

For each pair of offsets at a station, the per-seed differences d_k of their
labels estimate the true difference D (their mean) and the noise var(d). Two
halves of m seeds each then order the pair alike with probability
Phi(z)^2 + (1 - Phi(z))^2, z = D / sqrt(var(d) / m). D^2 is estimated
without the noise's bias (mean^2 - var/n, at least 0). The prediction at the
dataset's own half size can be checked against `drbench dataset-stats`.

    scripts/seeds_needed.py DATA [SEEDS ...]
"""
import itertools
import json
import math
import os
import sys
from collections import defaultdict

if len(sys.argv) < 2:
    sys.exit(__doc__)
src = sys.argv[1]
totals = [int(a) for a in sys.argv[2:]] or [8, 16, 32, 64, 128]
with open(os.path.join(src, "manifest.json")) as f:
    samples = json.load(f)["samples"]
cells = defaultdict(dict)  # (scene, station) -> offset -> seed -> drift
for s in samples:
    cells[(s["scene"], s["station"])].setdefault(s["offset_m"], {})[s["seed"]] = s["drift_m"]
pairs = []  # (D^2 estimate, var(d), seeds); fewer than 4 seeds give no usable var(d)
for offsets in cells.values():
    for a, b in itertools.combinations(sorted(offsets), 2):
        seeds = sorted(set(offsets[a]) & set(offsets[b]))
        n = len(seeds)
        if n < 4:
            continue
        d = [offsets[a][k] - offsets[b][k] for k in seeds]
        mean = sum(d) / n
        var = sum((x - mean) ** 2 for x in d) / (n - 1)
        pairs.append((max(mean * mean - var / n, 0.0), var, n))
phi = lambda z: 0.5 * (1.0 + math.erf(z / math.sqrt(2.0)))
print(f"{len(pairs)} pairs of offsets at {len(cells)} stations, {max(p[2] for p in pairs)} seeds")
for total in totals:
    m = total // 2
    agree = []
    for d2, var, _ in pairs:
        if var == 0.0:
            agree.append(1.0 if d2 > 0 else 0.5)
            continue
        p = phi(math.sqrt(d2) / math.sqrt(var / m))
        agree.append(p * p + (1 - p) * (1 - p))
    print(f"{total:4} seeds ({m} vs {m}): predicted split-half agreement on pairs {sum(agree) / len(agree):.3f}")
