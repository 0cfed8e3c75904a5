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
Then the same for the default sensor against itself, its first two seeds
against the others (no seed in both): how far two small sets of seeds move
the answer with no change of the sensor at all, the yardstick for the
variants' moves (a variant's file has two seeds). Standard library only.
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


def per_seed(oracle_path, keep=lambda seed: True):
    """{scene: {offset: [APE per seed]}} from the oracle's kept drives, of the seeds `keep` takes."""
    summary = json.loads((oracle_path.with_suffix(".runs") / "summary.json").read_text())
    out = {}
    for e in sorted(summary["episodes"], key=lambda e: e["seed"]):
        if e["agent"].startswith("vc@") and not e.get("failure") and keep(e["seed"]):
            out.setdefault(e["scene"], {}).setdefault(float(e["agent"][3:]), []).append(e["ape_xy_m"]["mean"])
    return out


def agreement(name, a, b, key):
    """Spearman of two {offset: [APE]}'s means, its bootstrap 95% interval, and each one's least-APE offset."""
    offsets = sorted(set(a) & set(b))
    mean = lambda d: [statistics.mean(d[o]) for o in offsets]
    rho = spearman(mean(a), mean(b))
    rng = random.Random(f"{name}/{key}")
    draws = []
    for _ in range(2000):
        pick = lambda d: [statistics.mean(rng.choices(d[o], k=len(d[o]))) for o in offsets]
        draws.append(spearman(pick(a), pick(b)))
    draws = sorted(d for d in draws if d == d)
    lo, hi = draws[int(0.025 * (len(draws) - 1))], draws[int(0.975 * (len(draws) - 1))]
    least = lambda d: min(offsets, key=lambda o: statistics.mean(d[o]))
    return rho, lo, hi, least(a), least(b)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    base_path = Path(sys.argv[1])
    base, base_seeds = json.loads(base_path.read_text()), per_seed(base_path)
    best = {s["scene"]: s["best_offset_m"] for s in base["scenes"]}
    print("| scene | sensor | best offset, default (m) | best offset, variant (m) | Spearman of the offsets' APE [95%] |")
    print("|---|---|---:|---:|---:|")
    moved, rows, held, reversed_ = {}, {}, {}, []
    for path in map(Path, sys.argv[2:]):
        variant, seeds = json.loads(path.read_text()), per_seed(path)
        for s in variant["scenes"]:
            name = s["scene"]
            if name not in best:
                continue
            rho, lo, hi, _, _ = agreement(name, base_seeds[name], seeds[name], variant["sensor"])
            key = variant["sensor"]
            rows[key] = rows.get(key, 0) + 1
            moved[key] = moved.get(key, 0) + (s["best_offset_m"] != best[name])
            held[key] = held.get(key, 0) + (lo > 0)
            if hi < 0:
                reversed_.append(f"{name} under {key} ({rho:.2f} [{lo:.2f}, {hi:.2f}])")
            print(
                f"| {name} | {key} | {best[name]:+.2f} | {s['best_offset_m']:+.2f} | {rho:.2f} [{lo:.2f}, {hi:.2f}] |"
            )
    # The yardstick: the default sensor, its first two seeds against the rest, on the variants' scenes.
    scenes = sorted({s["scene"] for p in sys.argv[2:] for s in json.loads(Path(p).read_text())["scenes"]} & set(best))
    all_seeds = sorted({e["seed"] for e in json.loads((base_path.with_suffix(".runs") / "summary.json").read_text())["episodes"]})
    first = set(all_seeds[:2])
    a, b = per_seed(base_path, lambda k: k in first), per_seed(base_path, lambda k: k not in first)
    yard = f"default, seeds {min(first)}-{max(first)} against the other {len(all_seeds) - len(first)}"
    for name in scenes:
        rho, lo, hi, least_a, least_b = agreement(name, b[name], a[name], yard)
        rows[yard] = rows.get(yard, 0) + 1
        moved[yard] = moved.get(yard, 0) + (least_a != least_b)
        held[yard] = held.get(yard, 0) + (lo > 0)
        print(f"| {name} | {yard} | {least_b:+.2f} | {least_a:+.2f} | {rho:.2f} [{lo:.2f}, {hi:.2f}] |")
    print()
    for key in rows:
        print(
            f"- {key}: the best offset moved on {moved[key]} of {rows[key]} scenes; the order of the offsets held "
            f"(Spearman's interval above 0) on {held[key]}."
        )
    print(
        f"\nWith {len(first)} seeds the default sensor itself moves the best offset on {moved[yard]} of {rows[yard]} scenes, so a "
        "variant's moved best offset alone does not show that the sensor moved it. "
        + (
            "The order of the offsets is reversed beyond the seeds' noise (Spearman's interval below 0) on "
            + "; ".join(reversed_)
            + ": there the answer hangs on the sensor model."
            if reversed_
            else "No variant reverses the order of the offsets beyond the seeds' noise."
        )
    )

if __name__ == "__main__":
    main()
