#!/usr/bin/env python3
"""Writes a dataset manifest with only the first K seeds of another, so that
`drbench dataset-stats` can show how a label's split-half agreement grows
with the seeds (the images are not copied: dataset-stats reads the manifest
alone).

    scripts/subset_seeds.py DATA K OUT && drbench dataset-stats OUT
"""
import json
import os
import sys

if len(sys.argv) != 4:
    sys.exit(__doc__)
src, k, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
with open(os.path.join(src, "manifest.json")) as f:
    manifest = json.load(f)
seeds = sorted({s["seed"] for s in manifest["samples"]})[:k]
manifest["samples"] = [s for s in manifest["samples"] if s["seed"] in seeds]
os.makedirs(out, exist_ok=True)
with open(os.path.join(out, "manifest.json"), "w") as f:
    json.dump(manifest, f)
print(f"{len(manifest['samples'])} samples of seeds {seeds} -> {out}/manifest.json")
