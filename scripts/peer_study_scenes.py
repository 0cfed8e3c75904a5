#!/usr/bin/env python3
"""Writes scenes/peer_study/: scenes/backdrop/dense_one_side_backdrop.yaml
with one kind of street structure changed at a time, for the experiment on
where a peer odometry's error comes from (docs/notes/2026-12-24-peer-odometry-on-street-sweeps.md).

Usage: scripts/peer_study_scenes.py   (from the repository's root; rewrites the files)

The variants' random choices (building lengths and gaps, parked cars' gaps,
furniture) are drawn from fixed seeds, so the files are the same each time.
"""

import random
from pathlib import Path

BASE = Path("scenes/backdrop/dense_one_side_backdrop.yaml")
OUT = Path("scenes/peer_study")


def base_head():
    """The scene up to its backdrop: road, ego, the roadside rows and the sign."""
    head = BASE.read_text().partition("  # The backdrop:")[0]
    return "\n".join(line for line in head.split("\n") if not line.startswith("#")).rstrip()


def building(length, height, s, d, facade=False):
    extra = ", facade: {}" if facade else ""
    return f"  - building: {{ length: {length:.1f}, depth: 10, height: {height:.1f}{extra} }}\n    at: {{ s: {s:.1f}, d: {d:.1f} }}"


def regular(facade=False):
    """The backdrop as it is: 20 m blocks every 25 m, 10 m high, faces at
    20 m; with `facade`, each face in storeys of windows and balconies
    (the schema's default façade)."""
    return [building(20, 10, s, d, facade) for d in (20, -20) for s in range(0, 175, 25)]


def irregular(rng, setbacks):
    """Blocks 12-28 m long with 2-9 m gaps; with `setbacks`, faces 20-23 m
    out and 7-16 m high."""
    out = []
    for d in (20, -20):
        s = rng.uniform(0, 5)
        while s < 170:
            length = min(rng.uniform(12, 28), 175 - s)
            height = rng.uniform(7, 16) if setbacks else 10
            out.append(building(length, height, s, d + (rng.uniform(0, 3) if setbacks else 0) * (1 if d > 0 else -1)))
            s += length + rng.uniform(2, 9)
    return out


def relief():
    """The regular blocks, each face given full-height pillars and recesses
    every 4 m (a wall 0.3 m proud of the face)."""
    out = []
    for d in (20, -20):
        for s in range(0, 175, 25):
            out.append(building(20, 10, s, d))
            face = d - 0.3 if d > 0 else d + 0.3
            out.append(
                "  - wall: { length: 20, height: 10, thickness: 0.3, pillars: { spacing: 4, width: 0.6, depth: 0.3 }, "
                f"recesses: {{ spacing: 4, width: 1.5, depth: 0.3 }} }}\n    at: {{ s: {s}, d: {face} }}"
            )
    return out


def parked(rng):
    """Cars standing at both curbs (vehicles of speed 0), 0.8-2 m apart, a
    quarter of the gaps 6-20 m."""
    cars = []
    for d in (6.0, -6.0):
        s = rng.uniform(2, 8)
        while s < 170:
            cars.append(f"  - {{ d: {d}, start_s: {s:.1f}, speed: 0 }}")
            s += 4.5 + (rng.uniform(6, 20) if rng.random() < 0.25 else rng.uniform(0.8, 2.0))
    return cars


def furniture(rng):
    """On the bare right sidewalk: lamp posts every 25 m, bollards every 13
    m, six bushes and six bins."""
    out = [
        "  - pole: { radius: 0.1, height: 8 }\n    row: { side: right, offset: 7.6, start: 10, end: 170, spacing: 25, jitter: 2 }",
        "  - pole: { radius: 0.08, height: 1.0 }\n    row: { side: right, offset: 7.4, start: 3, end: 170, spacing: 13, jitter: 3 }",
    ]
    for k in range(6):
        s = 12 + 26 * k + rng.uniform(-4, 4)
        out.append(f"  - hedge: {{ length: {rng.uniform(3, 8):.1f}, height: 1.0, depth: 0.8 }}\n    at: {{ s: {s:.1f}, d: -9.2 }}")
        out.append(f"  - building: {{ length: 0.6, depth: 0.6, height: 1.1 }}\n    at: {{ s: {s + 10:.1f}, d: -7.3 }}")
    return out


def write(name, what, objects, traffic=(), head=None):
    text = f"# {name}: dense_one_side_backdrop with {what}. A scene of the peer-odometry\n"
    text += "# experiment (scripts/peer_study_scenes.py), not a benchmark scene.\n"
    text += (head or base_head()) + "\n" + "\n".join(objects) + "\n"
    if traffic:
        text += "traffic:\n" + "\n".join(traffic) + "\n"
    (OUT / f"{name}.yaml").write_text(text)


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    write("b0_regular", "its backdrop as it is", regular())
    write("b1_irregular", "blocks of irregular length and gap", irregular(random.Random(4401), False))
    write("b2_irregular_setbacks", "blocks of irregular length, gap, setback and height", irregular(random.Random(4401), True))
    write("b3_relief", "pillars and recesses on every face", relief())
    write("b8_facades", "storeys of windows and balconies on every face (the default façade)", regular(True))
    write("b4_parked", "cars parked at both curbs", regular(), parked(random.Random(4402)))
    write("b5_furniture", "lamps, bollards, bushes and bins on the bare side", regular() + furniture(random.Random(4403)))
    jittered = base_head().replace("spacing: 6, jitter: 0.6", "spacing: 6, jitter: 2.5")
    jittered = jittered.replace("spacing: 8, jitter: 1.0", "spacing: 8, jitter: 1.9")
    write("b7_rows_jittered", "its pole and tree rows jittered 4 times as much", regular(), head=jittered)
    write(
        "b6_all",
        "irregular blocks, setbacks, parked cars and furniture",
        irregular(random.Random(4401), True) + furniture(random.Random(4403)),
        parked(random.Random(4402)),
    )


if __name__ == "__main__":
    main()
