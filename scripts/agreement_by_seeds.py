#!/usr/bin/env python3
"""The labels' split-half agreement (pairs / triplets) against the number of
seeds, from one dataset: its first K seeds for each K, for the whole dataset
and each scene, as printed by `drbench dataset-stats --json` on a manifest
cut to them (`subset_seeds.py`). Prints a markdown table.

    scripts/agreement_by_seeds.py DATA [--seeds 8,16,32,64,100] [--drbench target/release/drbench]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from subset_seeds import subset, write  # noqa: E402

LABELS = [("drift", "drift over the stretch"), ("rate", "drift rate"), ("spread", "spread")]


def stats(drbench, manifest):
    with tempfile.TemporaryDirectory() as tmp:
        write(manifest, tmp)
        out = subprocess.run([drbench, "dataset-stats", tmp, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def cell(label):
    half = label.get("split_half")
    if not half or half.get("pairs") is None:
        return "-"
    return f"{half['pairs']:.3f} / {half['triplets']:.3f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data")
    ap.add_argument("--seeds", default="8,16,32,64,100")
    ap.add_argument("--drbench", default="target/release/drbench")
    args = ap.parse_args()
    with open(os.path.join(args.data, "manifest.json")) as f:
        manifest = json.load(f)
    scenes = sorted({s["scene"] for s in manifest["samples"]})
    print("| scenes | seeds (halves) | stations | " + " | ".join(name for _, name in LABELS) + " |")
    print("|---|---|---:|" + "---:|" * len(LABELS))
    for scene in [None] + (scenes if len(scenes) > 1 else []):
        for k in [int(k) for k in args.seeds.split(",")]:
            s = stats(args.drbench, subset(manifest, k, scene))
            halves = f"{s['seeds']} ({s['seeds'] // 2} vs {s['seeds'] // 2})"
            row = [scene or f"all {len(scenes)}", halves, str(s["stations"])]
            print("| " + " | ".join(row + [cell(s[key]) for key, _ in LABELS]) + " |")


if __name__ == "__main__":
    main()
