#!/usr/bin/env python3
"""Drift against the lateral offset: a table and a figure from a study.

Usage:
    drbench study SCENES --seeds 5 --offsets=-5,-2.5,0,2.5,5 --json > study.json
    scripts/plot_offsets.py study.json --out DIR     # DIR/offsets.md, DIR/offsets.png

Per (scene, offset): the mean over seeds of the APE in the ground plane and
the half-width of its 95% confidence interval (Student's t), as `drbench
study` prints them; per scene, whether the best offset's interval overlaps
the worst's (if it does, where the car drives is not distinguishable on that
scene with these seeds). The figure needs matplotlib.
"""

import argparse
import json
import math
from collections import defaultdict
from pathlib import Path

T_975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228]


def mean_ci95(values):
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, float("nan")
    var = sum((v - mean) ** 2 for v in values) / (n - 1)
    t = T_975[n - 2] if n - 2 < len(T_975) else 1.96
    return mean, t * math.sqrt(var / n)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("study", type=Path)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    rows = json.loads(args.study.read_text())
    by_scene = defaultdict(dict)
    for r in rows:
        if r["offset_m"] is None:
            continue
        by_scene[r["scene"]][r["offset_m"]] = mean_ci95([e["ape_xy_m"] for e in r["errors"]])
    offsets = sorted({o for s in by_scene.values() for o in s})
    seeds = max(len(r["errors"]) for r in rows)
    args.out.mkdir(parents=True, exist_ok=True)
    lines = [
        f"APE in the ground plane (m), `vc` holding each lateral offset (m, + left), mean ± 95% CI over {seeds} seeds.",
        "",
        "| scene | " + " | ".join(f"{o:+.1f}" for o in offsets) + " | best | distinguishable |",
        "|---|" + "---:|" * len(offsets) + "---:|---|",
    ]
    for scene in sorted(by_scene):
        cells = by_scene[scene]
        best = min(cells, key=lambda o: cells[o][0])
        worst = max(cells, key=lambda o: cells[o][0])
        (bm, bh), (wm, wh) = cells[best], cells[worst]
        apart = bm + bh < wm - wh
        row = " | ".join(f"{cells[o][0]:.3f} ± {cells[o][1]:.3f}" if o in cells else "-" for o in offsets)
        verdict = "yes: best below worst" if apart else "no: intervals overlap"
        lines.append(f"| {scene} | {row} | {best:+.1f} | {verdict} |")
    (args.out / "offsets.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib not installed: no figure)")
        return
    scenes = sorted(by_scene)
    cols = 5
    fig, axes = plt.subplots(math.ceil(len(scenes) / cols), cols, figsize=(3.2 * cols, 2.8 * math.ceil(len(scenes) / cols)), squeeze=False)
    for ax, scene in zip(axes.flat, scenes):
        os_ = sorted(by_scene[scene])
        ax.errorbar(os_, [by_scene[scene][o][0] for o in os_], yerr=[by_scene[scene][o][1] for o in os_], marker="o", capsize=3)
        ax.set_title(scene, fontsize=8)
        ax.set_xlabel("lateral offset d (m, + left)", fontsize=7)
        ax.set_ylabel("APE xy (m)", fontsize=7)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(scenes):]:
        ax.axis("off")
    fig.suptitle(f"Drift against where the car drives: vc, mean ± 95% CI over {seeds} seeds", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.out / "offsets.png", dpi=110)


if __name__ == "__main__":
    main()
