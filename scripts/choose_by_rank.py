#!/usr/bin/env python3
"""What choosing an offset by the ranker's score would gain, before any agent
is built: at every station of a dataset and every seed, the offset whose image
of that seed the ranker ranks highest, priced in the labels (the mean drift
over the other seeds, so that no choice is scored on its own image's noise).

    drbench explain DATASET --ranks-out RANKS --out DIR
    python3 scripts/choose_by_rank.py DATASET RANKS

Beside it, the same regret for fixed choices: each offset held everywhere,
the best fixed offset of each scene (chosen on the same labels: optimistic),
and the centre of the offsets. The regret is the chosen offset's mean label
minus the station's least (m of drift over the stretch ahead), per station
and seed, averaged.
"""

import argparse
import json
import os
import statistics
from collections import defaultdict


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dataset")
    ap.add_argument("ranks")
    args = ap.parse_args()
    m = json.load(open(os.path.join(args.dataset, "manifest.json")))
    z = [float(line) for line in open(args.ranks)]
    if len(z) != len(m["samples"]):
        raise SystemExit(f"{args.ranks}: {len(z)} ranks for {len(m['samples'])} images")
    # (scene, station) -> offset -> seed -> (label, rank)
    at = defaultdict(lambda: defaultdict(dict))
    for s, r in zip(m["samples"], z):
        at[(s["scene"], s["station"])][s["offset_m"]][s["seed"]] = (s["drift_m"], r)
    offsets = sorted(m["offsets_m"])
    regret = defaultdict(lambda: defaultdict(list))  # scene -> choice -> regrets
    for (scene, _), by_offset in at.items():
        seeds = sorted(set.intersection(*(set(v) for v in by_offset.values())))
        if len(seeds) < 2 or len(by_offset) != len(offsets):
            continue
        for k in seeds:
            # The labels of the other seeds.
            label = {o: statistics.fmean(by_offset[o][j][0] for j in seeds if j != k) for o in offsets}
            least = min(label.values())
            chosen = max(offsets, key=lambda o: by_offset[o][k][1])
            regret[scene]["ranker"].append(label[chosen] - least)
            for o in offsets:
                regret[scene][o].append(label[o] - least)
    print("scene,ranker_m,centre_m,best_fixed_m,best_fixed_offset_m,worst_fixed_m")
    pooled = defaultdict(list)
    for scene in sorted(regret):
        r = regret[scene]
        fixed = {o: statistics.fmean(r[o]) for o in offsets}
        best = min(fixed, key=fixed.get)
        centre = offsets[len(offsets) // 2]
        print(
            f"{scene},{statistics.fmean(r['ranker']):.4f},{fixed[centre]:.4f},{fixed[best]:.4f},{best},"
            f"{max(fixed.values()):.4f}"
        )
        pooled["ranker"] += r["ranker"]
        pooled["centre"] += r[centre]
        pooled["best fixed"] += r[best]
    print()
    for k, v in pooled.items():
        print(f"# pooled {k}: {statistics.fmean(v):.4f} m over {len(v)} (station, seed)")


if __name__ == "__main__":
    main()
