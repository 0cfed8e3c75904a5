#!/usr/bin/env python3
"""Writes a dataset of the first K scenes of another (in manifest order),
images and classes included, so that `drbench train` can show how a model
grows with the scenes it trains on. The images near traffic that were left
out are counted for the whole dataset only, so the cut does not say how many
of them were its scenes' (`near_traffic_dropped` is left out).

    scripts/first_scenes.py DATA K OUT && drbench train OUT --out MODEL ...
"""
import argparse
import json
import os

PIXELS = 16 * 1800  # one image: u16 per pixel in images.bin, u8 in classes.bin


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data")
    ap.add_argument("k", type=int)
    ap.add_argument("out")
    args = ap.parse_args()
    with open(os.path.join(args.data, "manifest.json")) as f:
        manifest = json.load(f)
    scenes = list(dict.fromkeys(s["scene"] for s in manifest["samples"]))[: args.k]
    keep = [i for i, s in enumerate(manifest["samples"]) if s["scene"] in scenes]
    os.makedirs(args.out, exist_ok=True)
    for name, size in [("images.bin", 2 * PIXELS), ("classes.bin", PIXELS)]:
        with open(os.path.join(args.data, name), "rb") as src, open(os.path.join(args.out, name), "wb") as dst:
            for i in keep:
                src.seek(i * size)
                dst.write(src.read(size))
    cut = {k: v for k, v in manifest.items() if k != "near_traffic_dropped"}
    cut["samples"] = [manifest["samples"][i] for i in keep]
    cut["command"] = f"scripts/first_scenes.py {args.data} {args.k} {args.out} (of: {manifest['command']})"
    # The manifest last, as drbench writes a dataset: without it the directory is no dataset.
    with open(os.path.join(args.out, "manifest.json"), "w") as f:
        json.dump(cut, f)
    print(f"{len(keep)} images of {len(scenes)} scenes -> {args.out}")


if __name__ == "__main__":
    main()
