#!/usr/bin/env python3
"""Does the oracle's choice hang on the sensor model?

Usage:
    drbench oracle SCENES --out base.json
    drbench oracle SCENES --sensor double-noise --out variant.json
    scripts/oracle_sensitivity.py base.json variant.json [...] > sensitivity.md

For each variant's oracle file and each scene it shares with the base file:
the best offset under both, and the Spearman rank correlation of the
offsets' mean APE between the two, with a 95% bootstrap interval over the
seeds (each file's seeds resampled, from the episodes its drives left in
FILE's `.runs` directory). 1 is the same order of offsets, 0 none.
Standard library only.
"""

import json
import random
import statistics
import sys
from pathlib import Path


def ranks(values):
    order = sorted(range(len(values)), key=lambda i: values[i])
    r = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2.0
        i = j + 1
    return r


def spearman(a, b):
    ra, rb = ranks(a), ranks(b)
    ma, mb = statistics.mean(ra), statistics.mean(rb)
    num = sum((x - ma) * (y - mb) for x, y in zip(ra, rb))
    den = (sum((x - ma) ** 2 for x in ra) * sum((y - mb) ** 2 for y in rb)) ** 0.5
    return num / den if den > 0 else float("nan")


def per_seed(oracle_path):
    """{scene: {offset: [APE per seed]}} from the oracle's kept drives."""
    summary = json.loads((oracle_path.with_suffix(".runs") / "summary.json").read_text())
    out = {}
    for e in summary["episodes"]:
        if e["agent"].startswith("vc@") and not e.get("failure"):
            out.setdefault(e["scene"], {}).setdefault(float(e["agent"][3:]), []).append(e["ape_xy_m"]["mean"])
    return out


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    base_path = Path(sys.argv[1])
    base, base_seeds = json.loads(base_path.read_text()), per_seed(base_path)
    best = {s["scene"]: s["best_offset_m"] for s in base["scenes"]}
    print("| scene | sensor | best offset, default (m) | best offset, variant (m) | Spearman of the offsets' APE [95%] |")
    print("|---|---|---:|---:|---:|")
    moved = 0
    rows = 0
    for path in map(Path, sys.argv[2:]):
        variant, seeds = json.loads(path.read_text()), per_seed(path)
        for s in variant["scenes"]:
            name = s["scene"]
            if name not in best:
                continue
            offsets = sorted(set(base_seeds[name]) & set(seeds[name]))
            mean = lambda d: [statistics.mean(d[o]) for o in offsets]
            rho = spearman(mean(base_seeds[name]), mean(seeds[name]))
            rng = random.Random(f"{name}/{variant['sensor']}")
            draws = []
            for _ in range(2000):
                pick = lambda d: [statistics.mean(rng.choices(d[o], k=len(d[o]))) for o in offsets]
                draws.append(spearman(pick(base_seeds[name]), pick(seeds[name])))
            draws = sorted(d for d in draws if d == d)
            lo, hi = draws[int(0.025 * (len(draws) - 1))], draws[int(0.975 * (len(draws) - 1))]
            rows += 1
            moved += s["best_offset_m"] != best[name]
            print(
                f"| {name} | {variant['sensor']} | {best[name]:+.2f} | {s['best_offset_m']:+.2f} | {rho:.2f} [{lo:.2f}, {hi:.2f}] |"
            )
    print(f"\nThe best offset moved on {moved} of {rows} (scene, variant) pairs.")


if __name__ == "__main__":
    main()
