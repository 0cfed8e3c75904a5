#!/usr/bin/env python3
"""Where along its chain `ours` loses the headroom: per station of the static
scenes, the regret, in the dataset's labels, of the offset each stage gives.

The labels (a dataset of the scenes on seeds the benchmark does not use, e.g.
`drbench dataset <the static scenes> --offsets=... --seeds 12 --first-seed 100`)
say, at every station and offset, the mean drift over the next stretch of a
car holding that offset. Of each agent's drives (a run with its telemetry), the
script reads, per station, the lateral target its perception gave (`y_feat_m`)
and the offset it reached (the true pose), and prices both in the labels: the
regret is the label of the nearest offset driven minus the station's least.
The perception's regret is its target's; the planner adds what lies between the
target and the offset reached. The drift itself is in the run's summary.

    python3 scripts/perception_diagnosis.py DATASET RUN_DIR... [--agents ours,perception-oracle,vc]

The static scenes are straight roads along +x from x = 0 with the centre
line at y = 0 (the script checks the first): s is x and d is y.
"""

import argparse
import csv
import json
import math
import os
import statistics
from collections import defaultdict


def labels(dataset):
    """{scene: {station: (s_m, {offset: mean drift})}} over the seeds."""
    m = json.load(open(os.path.join(dataset, "manifest.json")))
    acc = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    where = defaultdict(dict)
    for s in m["samples"]:
        acc[s["scene"]][s["station"]][s["offset_m"]].append(s["drift_m"])
        where[s["scene"]][s["station"]] = s["s_m"]
    out = {}
    for scene, stations in acc.items():
        out[scene] = {
            k: (where[scene][k], {o: statistics.fmean(v) for o, v in offs.items()}) for k, offs in stations.items()
        }
    return out, sorted(m["offsets_m"])


def read_drive(dirpath):
    """[(time, x, y)] of the true sensor poses, and {time: y_feat} if any."""
    poses = []
    with open(os.path.join(dirpath, "groundtruth.tum")) as f:
        for line in f:
            t, x, y = (float(v) for v in line.split()[:3])
            poses.append((round(t, 3), x, y))
    feat = {}
    tele = os.path.join(dirpath, "telemetry.csv")
    if os.path.exists(tele):
        with open(tele) as f:
            for row in csv.DictReader(f):
                if row.get("y_feat_m"):
                    feat[round(float(row["time_s"]), 3)] = float(row["y_feat_m"])
    return poses, feat


def nearest(offsets, d):
    return min(offsets, key=lambda o: abs(o - d))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dataset")
    ap.add_argument("runs", nargs="+", help="run directories (their episodes are looked up in each)")
    ap.add_argument("--agents", default="ours,perception-oracle,vc")
    args = ap.parse_args()
    table, offsets = labels(args.dataset)
    agents = args.agents.split(",")
    print(f"# regret in the labels of {args.dataset} (mean drift over 20 m, m), per station, mean over seeds")
    print("scene,agent,stations,least_label_m,target_regret_m,reached_regret_m,target_is_best,reached_is_best")
    pooled = defaultdict(lambda: defaultdict(list))
    for scene in sorted(table):
        stations = sorted(table[scene].items(), key=lambda kv: kv[1][0])
        for agent in agents:
            rows = []
            drives = sorted(
                os.path.join(run, scene, d)
                for run in args.runs
                if os.path.isdir(os.path.join(run, scene))
                for d in os.listdir(os.path.join(run, scene))
                if d.startswith(agent + "-seed")
            )
            for drive in drives:
                poses, feat = read_drive(drive)
                if abs(poses[0][2]) > 6.0:
                    raise SystemExit(f"{scene}: the first pose is not near y = 0; is the road straight along x?")
                k = 0
                for _, (s_m, lab) in stations:
                    # The first frame at or past the station.
                    while k < len(poses) and poses[k][1] < s_m:
                        k += 1
                    if k == len(poses):
                        break
                    t, _, y = poses[k]
                    least = min(lab.values())
                    reached = lab.get(nearest(lab.keys(), y))
                    target = feat.get(t)
                    target_label = lab.get(nearest(lab.keys(), target)) if target is not None else None
                    rows.append((least, target_label, reached))
            if not rows:
                continue
            least = statistics.fmean(r[0] for r in rows)
            reached = statistics.fmean(r[2] - r[0] for r in rows)
            with_target = [r for r in rows if r[1] is not None]
            target = statistics.fmean(r[1] - r[0] for r in with_target) if with_target else math.nan
            t_best = sum(r[1] == r[0] for r in with_target) / len(with_target) if with_target else math.nan
            r_best = sum(r[2] == r[0] for r in rows) / len(rows)
            print(f"{scene},{agent},{len(rows)},{least:.4f},{target:.4f},{reached:.4f},{t_best:.2f},{r_best:.2f}")
            pooled[agent]["target"].extend(r[1] - r[0] for r in with_target)
            pooled[agent]["reached"].extend(r[2] - r[0] for r in rows)
            pooled[agent]["least"].extend(r[0] for r in rows)
    print()
    print("# pooled over the scenes' stations")
    for agent in agents:
        p = pooled[agent]
        if not p["reached"]:
            continue
        target = statistics.fmean(p["target"]) if p["target"] else math.nan
        print(
            f"{agent}: least label {statistics.fmean(p['least']):.4f} m; regret of the target {target:.4f} m, "
            f"of the offset reached {statistics.fmean(p['reached']):.4f} m, over {len(p['reached'])} station drives"
        )


if __name__ == "__main__":
    main()
