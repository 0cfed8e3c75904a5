#!/usr/bin/env python3
"""What a dataset's drift label is made of: per (scene, station, offset),
the mean over the seeds of the odometry's ground-plane error vector (the
bias the seeds share) and the spread of the vectors about it (the scatter
the noise causes, `--label spread`). Prints their medians, and how often
each of |mean error| and spread orders a station's pairs of offsets as the
mean drift does (chance 0.5), and the floor of the ranking loss on these
labels: the mean binary entropy of the pairs' soft targets p =
Phi(gap / sqrt(se_a^2 + se_b^2)), as `stations.rs` makes them (se = sd /
sqrt(n)), which no model's loss can go below. Reads the manifest alone;
needs a dataset made with the error vectors and at least two seeds.

    scripts/label_parts.py DATA
"""
import collections
import itertools
import json
import math
import os
import statistics
import sys

if len(sys.argv) != 2:
    sys.exit(__doc__)
with open(os.path.join(sys.argv[1], "manifest.json")) as f:
    samples = json.load(f)["samples"]
groups = collections.defaultdict(list)
for s in samples:
    if s.get("error_xy_m") is None:
        sys.exit(f"{sys.argv[1]}: samples without error_xy_m (a dataset made before it was recorded)")
    groups[(s["scene"], s["station"], s["offset_m"])].append(s)
stations = collections.defaultdict(dict)
for (scene, station, offset), g in groups.items():
    n = len(g)
    if n < 2:
        continue
    drift = sum(s["drift_m"] for s in g) / n
    errors = [s["error_xy_m"] for s in g]
    mean = [sum(e[k] for e in errors) / n for k in (0, 1)]
    spread = math.sqrt(sum((e[0] - mean[0]) ** 2 + (e[1] - mean[1]) ** 2 for e in errors) / (n - 1))
    se = math.sqrt(sum((s["drift_m"] - drift) ** 2 for s in g) / (n - 1) / n)
    stations[(scene, station)][offset] = (drift, mean, spread, se)
values = [v for offsets in stations.values() for v in offsets.values()]
if not values:
    sys.exit(f"{sys.argv[1]}: no (scene, station, offset) with two seeds")
print(f"{len(values)} (scene, station, offset)s; medians (m):")
print(f"  mean drift {statistics.median(v[0] for v in values):.4f}")
print(f"  |mean error| {statistics.median(math.hypot(*v[1]) for v in values):.4f}"
      f" (along {statistics.median(v[1][0] for v in values):+.4f}, across {statistics.median(v[1][1] for v in values):+.4f})")
print(f"  spread {statistics.median(v[2] for v in values):.4f}")
pairs = bias = spread = 0
entropy = []
for offsets in stations.values():
    for a, b in itertools.combinations(sorted(offsets), 2):
        (da, ma, sa, ea), (db, mb, sb, eb) = offsets[a], offsets[b]
        noise = math.hypot(ea, eb)
        p = 0.5 * (1.0 + math.erf((db - da) / noise / math.sqrt(2.0))) if noise > 0 else (1.0 if db > da else 0.5)
        entropy.append(-sum(q * math.log(q) for q in (p, 1.0 - p) if q > 0))
        if da == db:
            continue
        pairs += 1
        bias += (math.hypot(*ma) < math.hypot(*mb)) == (da < db)
        spread += (sa < sb) == (da < db)
print(f"pairs ordered as the mean drift orders them ({pairs}): |mean error| {bias / pairs:.3f}, spread {spread / pairs:.3f}")
print(f"ranking loss floor (mean binary entropy of the {len(entropy)} pairs' soft targets): {sum(entropy) / len(entropy):.3f}")
