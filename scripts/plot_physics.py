#!/usr/bin/env python3
"""Figures of the drift-physics study's items (a)-(d) from `drbench study`'s tables.

Usage:
    drbench study scenes/physics/*.yaml scenes/ablation/*.yaml --seeds 5 > spacing.md
    drbench study scenes/ablation/pole_spacing_8m.yaml scenes/walls_corridor.yaml --seeds 5 \\
        --sensor half-noise,default,double-noise > noise.md
    scripts/plot_physics.py --spacing spacing.md [--noise noise.md] --out DIR   # DIR/physics.png

Reads the markdown tables `drbench study` prints (the committed
results/physics/*.md), so the figure can be redrawn without rerunning the
drives. Panels: (a) and (b) APE xy against the pole spacing with nothing
and with dense trees opposite, (c) against the crowns' extinction
coefficient, (d) against the range noise; each point is the mean over seeds
with its 95% interval as the study printed it. Needs matplotlib.
"""

import argparse
import re
from pathlib import Path


def rows(path):
    """The table's rows as dicts keyed by the header's cells."""
    lines = [l for l in Path(path).read_text().splitlines() if l.startswith("|")]
    header = [c.strip() for c in lines[0].strip("|").split("|")]
    out = []
    for line in lines[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        out.append(dict(zip(header, cells)))
    return out


def ape(row):
    """(mean, half-width) of the row's APE xy cell, "0.314 ± 0.032"."""
    mean, half = row["APE xy (m, 95% CI)"].split("±")
    return float(mean), float(half)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--spacing", type=Path, required=True, help="the study of scenes/physics and scenes/ablation")
    parser.add_argument("--noise", type=Path, help="the range-noise study")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    spacing = [r for r in rows(args.spacing) if r["sensor"] == "default" and r["odometry"] == "default"]
    alone, trees, crowns = {}, {}, {}
    for r in spacing:
        if m := re.fullmatch(r"poles_alone_(\d+)m", r["scene"]):
            alone[int(m[1])] = ape(r)
        elif m := re.fullmatch(r"pole_spacing_(\d+)m", r["scene"]):
            trees[int(m[1])] = ape(r)
        elif m := re.fullmatch(r"trees_density_(\d+)_(\d+)", r["scene"]):
            crowns[float(f"{m[1]}.{m[2]}")] = ape(r)
    # The ablation's trees (0.9 /m) face the 8 m poles.
    if 8 in trees:
        crowns[0.9] = trees[8]
    panels = 2 + (args.noise is not None)
    fig, axes = plt.subplots(1, panels, figsize=(4.2 * panels, 3.6), sharey=True)

    def draw(ax, points, label, marker):
        xs = sorted(points)
        ax.errorbar(xs, [points[x][0] for x in xs], yerr=[points[x][1] for x in xs], marker=marker, capsize=3, label=label)

    draw(axes[0], alone, "(a) nothing opposite", "o")
    draw(axes[0], trees, "(b) dense trees opposite", "s")
    axes[0].set_xlabel("pole spacing (m)")
    axes[0].set_ylabel("APE xy (m), mean and 95% CI over seeds")
    axes[0].legend()
    draw(axes[1], crowns, "(c) crowns opposite 8 m poles", "^")
    axes[1].set_xscale("log")
    axes[1].set_xticks(sorted(crowns), [f"{c:g}" for c in sorted(crowns)])
    axes[1].minorticks_off()
    axes[1].set_xlabel("crown extinction coefficient (1/m)")
    axes[1].legend()
    if args.noise is not None:
        sigma = {"half-noise": 0.75, "default": 1.5, "double-noise": 3.0}
        by_scene = {}
        for r in rows(args.noise):
            if r["sensor"] in sigma:
                by_scene.setdefault(r["scene"], {})[sigma[r["sensor"]]] = ape(r)
        ax = axes[2]
        for scene, points in sorted(by_scene.items()):
            draw(ax, points, f"(d) {scene}", "d")
        ax.set_xlabel("range noise sigma (cm)")
        ax.legend()
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    args.out.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out / "physics.png", dpi=110)
    print(args.out / "physics.png")


if __name__ == "__main__":
    main()
