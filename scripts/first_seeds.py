#!/usr/bin/env python3
"""Makes a dataset of the first K seeds from the finished drives of an
unfinished `drbench dataset` run, without driving them again. The drives
are made seed by seed, so a long run stopped early has finished its first
seeds for every (scene, offset). This hard-links (no copy, no extra disk)
the drives of seeds below K from RUN/drives/ into OUT/drives/, and checks
that each of them is finished. Then the run's command with `--seeds K
--out OUT` reuses them all and writes the dataset; RUN is left as it was,
and the long run can go on (the same binary must run both, as a drive is
reused only by the build that made it). drbench writes each file by a
rename, so a drive it made again in OUT would replace the link there and
never change RUN's file.

    scripts/first_seeds.py RUN K OUT
    drbench dataset <the run's scenes> --seeds K --out OUT <the run's other options>
"""
import argparse
import os
import re
import sys

DRIVE = re.compile(r"^(?P<scene>.+)_(?P<offset>-?[0-9.e+-]+)_seed(?P<seed>[0-9]+)$")
DONE = "drive.json"  # written last, once the drive's images are


def first_seeds(run, k, out):
    """Links the finished drives of seeds below `k`; returns how many, and the unfinished ones."""
    src = os.path.join(run, "drives")
    linked, unfinished = 0, []
    for name in sorted(os.listdir(src)):
        m = DRIVE.match(name)
        if not m or int(m["seed"]) >= k:
            continue
        if not os.path.isfile(os.path.join(src, name, DONE)):
            unfinished.append(name)
            continue
        dst = os.path.join(out, "drives", name)
        os.makedirs(dst, exist_ok=True)
        for f in os.listdir(os.path.join(src, name)):
            target = os.path.join(dst, f)
            if not os.path.exists(target):
                os.link(os.path.join(src, name, f), target)
        linked += 1
    return linked, unfinished


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="the unfinished run's --out directory")
    ap.add_argument("k", type=int, help="seeds to take: 0 to K-1")
    ap.add_argument("out", help="the new dataset's directory")
    a = ap.parse_args()
    linked, unfinished = first_seeds(a.run, a.k, a.out)
    print(f"{linked} finished drives of seeds below {a.k} linked into {a.out}/drives")
    if unfinished:
        print(f"{len(unfinished)} not finished yet (the dataset command will drive them): {', '.join(unfinished[:5])}")
    sys.exit(0)
