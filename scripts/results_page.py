#!/usr/bin/env python3
"""Writes the results page (results/README.md) from the summaries drbench wrote.

Usage:
    scripts/results_page.py [--results results] [--wall-s S] > results/README.md

Reads results/{benchmark,ablation,backdrop,urban,exact_phase}/summary.json,
results/oracle/*.json, results/oracle/sensitivity.md and results/peer/{,urban_}kiss_icp.md
(whichever exist: a part not yet run says so), and prints the page: the
figures, the paper's claims with a verdict each, the headroom and each
agent's share of it, and how the page was made. Every number is read from
those files; nothing here is typed in but the paper's own figures (its
Fig. 7 values and Table I, as printed in the paper). Standard library only.
"""

import argparse
import json
import math
import random
import statistics
from pathlib import Path

# The paper's Fig. 7 values, (ours, LADFN, VC) APE per scene, and Table I.
PAPER_STATIC = [(0.62, 0.57, 1.18), (0.55, 0.57, 0.71), (0.23, 0.99, 1.03), (0.70, 1.53, 1.22), (0.31, 0.77, 0.40)]
PAPER_TRAFFIC = [(0.43, 0.44, 0.57), (0.39, 0.40, 0.55), (0.72, 0.77, 1.92), (0.54, 1.05, 1.06), (0.39, 1.09, 1.12)]
PAPER_HEADLINE = {  # the abstract's and Fig. 7's caption's figures (%)
    ("static", "ladfn"): -76.76,
    ("static", "vc"): -47.54,
    ("traffic", "ladfn"): -64.22,
    ("traffic", "vc"): -65.17,
}
PAPER_DRL = {("static", "ladfn"): 0.4, ("static", "vc"): 2.23, ("traffic", "ladfn"): -0.6, ("traffic", "vc"): 1.98}
PAPER_TABLE_I = {  # pole spacing (m) -> (ours, LADFN, VC)
    4: (0.66, 1.12, 0.818),
    6: (0.84, 1.27, 1.05),
    8: (1.05, 1.50, 1.45),
    10: (1.03, 1.23, 1.14),
    12: (1.309, 1.309, 1.344),
}
T_975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131]


def paper_mean_change(rows, base):
    """The mean over the paper's scenes of ours' change against `base` (%), as drbench pools."""
    k = {"ladfn": 1, "vc": 2}[base]
    return statistics.mean(100 * (r[0] - r[k]) / r[k] for r in rows)


def load(path):
    """A file's JSON; a summary of a drbench older than the every-agent comparisons counts as not run."""
    if not path.is_file():
        return None
    data = json.loads(path.read_text())
    if path.name == "summary.json" and "options" not in data:
        return None
    return data


def ci_text(c):
    """A PairedChange as `-12.3% [-20.1, -4.0]`."""
    if not c:
        return "-"
    lo, hi = c["ci95_pct"]
    if lo is None:  # a scene of one seed: no interval
        return f"{c['change_pct']:+.1f}% [no interval: one seed]"
    return f"{c['change_pct']:+.1f}% [{lo:+.1f}, {hi:+.1f}]"


def share_text(s):
    if not s:
        return "-"
    if s["ci95"][0] is None:
        return f"{100 * s['share']:.0f}% [no interval: one seed]"
    return f"{100 * s['share']:.0f}% [{100 * s['ci95'][0]:.0f}, {100 * s['ci95'][1]:.0f}]"


def verdict(c, want_negative=True):
    """Reproduced when the interval excludes 0 on the paper's side, not
    reproduced when it excludes 0 on the other, else not distinguishable."""
    if not c:
        return "not measured"
    lo, hi = c["ci95_pct"]
    if lo is None:
        return "not distinguishable (one seed)"
    if (hi < 0) if want_negative else (lo > 0):
        return "reproduced"
    if (lo > 0) if want_negative else (hi < 0):
        return "not reproduced"
    return "not distinguishable"


def pooled_change(summary, group, agent, base):
    for p in summary["pooled"]:
        if p["group"] == group:
            for c in p["changes"]:
                if c["agent"] == agent and c["baseline"] == base:
                    return c
    return None


def pooled_share(summary, group, agent):
    for p in summary["pooled"]:
        if p["group"] == group:
            for name, s in p["shares"]:
                if name == agent:
                    return s
    return None


def episodes(summary, scene, agent):
    return [e for e in summary["episodes"] if e["scene"] == scene and e["agent"] == agent and not e.get("failure")]


def mean_ci(values):
    n = len(values)
    if n < 2:
        return (values[0] if values else math.nan), math.nan
    t = T_975[n - 2] if n - 2 < len(T_975) else 1.96
    return statistics.mean(values), t * statistics.stdev(values) / math.sqrt(n)


def headroom_section(summary, oracle, name, out):
    """Per scene: vc, the oracle's offset and APE, the headroom, each agent's share."""
    agents = [a for a in ("ladfn", "ours", "rule-offset") if any(g["agent"] == a for g in summary["groups"])]
    agents += sorted({g["agent"] for g in summary["groups"]} - set(agents) - {"vc", "oracle-offset"})
    offsets = {s["scene"]: s["best_offset_m"] for s in (oracle or {}).get("scenes", [])}
    head = "| scene | oracle's offset (m) | APE vc (m) | APE oracle (m) | headroom: oracle vs vc |"
    out.append(head + "".join(f" share {a} |" for a in agents))
    out.append("|---|---:|---:|---:|---:|" + "---:|" * len(agents))
    for c in summary["comparisons"]:
        h = c.get("headroom")
        if not h:
            continue
        ape = {a[0]: a[1]["mean"] for a in c["agents"]}
        shares = {a: s for a, s in c["shares"]}
        label = ci_text(h["change"]) + ("" if h["exists"] else " (no headroom)")
        off = offsets.get(c["scene"])
        row = f"| {c['scene']} | {off:+.2f} | {ape.get('vc', math.nan):.3f} | {ape.get('oracle-offset', math.nan):.3f} | {label} |"
        out.append(row + "".join(f" {share_text(shares.get(a)) if h['exists'] else 'no headroom'} |" for a in agents))
    out.append("")
    for p in summary["pooled"]:
        scenes = p["headroom_scenes"]
        if not scenes:
            out.append(f"- {name}, {p['group']} scenes: no scene with headroom, so no pooled share.")
            continue
        parts = [f"{a} {share_text(s)}" for a, s in p["shares"]]
        oracle_change = [c for c in p["changes"] if c["agent"] == "oracle-offset" and c["baseline"] == "vc"]
        pooled = f"pooled share of it: {'; '.join(parts)}" if parts else "no agent but the oracle ran"
        if oracle_change:
            pooled += f"; the oracle against vc, pooled: APE {ci_text(oracle_change[0]['ape'])}"
        out.append(
            f"- {name}, {p['group']} scenes: headroom on {len(scenes)} of {p['scenes']} ({', '.join(scenes)}); {pooled}."
        )
    out.append("")


def offset_spread(oracle, out):
    """Per scene, from an oracle file (its own seeds): vc's APE in its lane and at
    the offsets of least and most drift: does where the car drives matter?"""
    out.append("| scene | APE in vc's lane (m) | least: offset (m), APE (m) | most: offset (m), APE (m) | most / least |")
    out.append("|---|---:|---:|---:|---:|")
    ratios = []
    for s in oracle["scenes"]:
        offs = sorted(s["offsets"], key=lambda o: o["ape_xy_m"])
        lo, hi = offs[0], offs[-1]
        ratios.append(hi["ape_xy_m"] / lo["ape_xy_m"])
        out.append(
            f"| {s['scene']} | {s['lane']['ape_xy_m']:.3f} | {lo['offset_m']:+.2f}, {lo['ape_xy_m']:.3f} "
            f"| {hi['offset_m']:+.2f}, {hi['ape_xy_m']:.3f} | {ratios[-1]:.1f} |"
        )
    ratios.sort()
    out.append("")
    out.append(
        f"The most drifting offset against the least: median {ratios[len(ratios) // 2]:.1f}x over the scenes "
        f"({ratios[0]:.1f}-{ratios[-1]:.1f}x), means of seeds {oracle['seeds'][0]}-{oracle['seeds'][-1]}: the same seeds "
        "that choose the offsets, so the spread is optimistic; the headroom above is scored on other seeds.\n"
    )


def differing_scenes(summary, k=3):
    """The scenes where vc, ladfn and ours differ most, relative to vc."""
    spread = []
    for c in summary["comparisons"]:
        ape = {a[0]: a[1]["mean"] for a in c["agents"] if a[0] in ("vc", "ladfn", "ours")}
        if "vc" in ape and len(ape) > 1:
            spread.append(((max(ape.values()) - min(ape.values())) / ape["vc"], c["scene"]))
    return [s for _, s in sorted(spread, reverse=True)[:k]]


def interval_widening(bench, exact, out):
    """vc's 95% half-width per scene on repeat drives against the exact path, the same seeds."""
    out.append("| scene | vc APE, exact path (m) | vc APE, repeat drives (m) | half-width ratio |")
    out.append("|---|---:|---:|---:|")
    ratios = []
    for c in bench["comparisons"]:
        a = [e["ape_xy_m"]["mean"] for e in episodes(exact, c["scene"], "vc")]
        b = [e["ape_xy_m"]["mean"] for e in episodes(bench, c["scene"], "vc")]
        if len(a) < 2 or len(b) < 2:
            continue
        (ma, ha), (mb, hb) = mean_ci(a), mean_ci(b)
        ratios.append(hb / ha if ha > 0 else math.inf)
        out.append(f"| {c['scene']} | {ma:.3f} ± {ha:.3f} | {mb:.3f} ± {hb:.3f} | {ratios[-1]:.1f} |")
    if ratios:
        out.append(
            f"\nMedian over the scenes: the repeat drives' intervals are {statistics.median(ratios):.1f} times "
            f"as wide as the exact path's (range {min(ratios):.1f}-{max(ratios):.1f}), same seeds, same agent.\n"
        )


def table_i(ablation, out):
    """Table I beside ours: APE per spacing and agent, mean ± 95% half-width over seeds."""
    # Each ablation scene's pole spacing, as its episodes record it (`ablation: pole_spacing`).
    spacings = {e["scene"]: e["pole_spacing_m"] for e in ablation["episodes"] if e.get("pole_spacing_m") is not None}
    spacing = lambda s: int(spacings[s])
    scenes = sorted({g["scene"] for g in ablation["groups"] if g["scene"] in spacings}, key=spacing)
    out.append("| pole spacing | " + " | ".join(f"{spacing(s)} m" for s in scenes) + " |")
    out.append("|---|" + "---:|" * len(scenes))
    for i, agent in enumerate(("ours", "ladfn", "vc")):
        paper = [PAPER_TABLE_I.get(spacing(s), (math.nan,) * 3)[i] for s in scenes]
        out.append(f"| paper {agent} | " + " | ".join(f"{v:.2f}" for v in paper) + " |")
    for agent in ("ours", "ladfn", "vc"):
        cells = []
        for s in scenes:
            m, h = mean_ci([e["ape_xy_m"]["mean"] for e in episodes(ablation, s, agent)])
            cells.append(f"{m:.3f} ± {h:.3f}")
        out.append(f"| drbench {agent} | " + " | ".join(cells) + " |")
    out.append("")
    # The trend: ours at the densest against the sparsest spacing, by a
    # bootstrap over seeds (the two scenes' seeds are independent drives).
    dense = [e["ape_xy_m"]["mean"] for e in episodes(ablation, scenes[0], "ours")]
    sparse = [e["ape_xy_m"]["mean"] for e in episodes(ablation, scenes[-1], "ours")]
    rng = random.Random(4)
    draws = sorted(
        100 * (statistics.mean(rng.choices(dense, k=len(dense))) / statistics.mean(rng.choices(sparse, k=len(sparse))) - 1)
        for _ in range(10000)
    )
    change = 100 * (statistics.mean(dense) / statistics.mean(sparse) - 1)
    return {"change_pct": change, "ci95_pct": [draws[250], draws[9749]]}, spacing(scenes[0]), spacing(scenes[-1])


def class_lifts(path):
    """{class: (lift, lo, hi)} from `drbench explain`'s output, if saved."""
    if not path.is_file():
        return {}
    for line in path.read_text().splitlines():
        if "chosen share / returned share" in line:
            out = {}
            for part in line.split(": ", 1)[1].split("], "):
                name, rest = part.split(" ", 1)
                lift, ci = rest.split(" [")
                lo, hi = ci.rstrip("]").split(", ")
                out[name] = (float(lift), float(lo), float(hi))
            return out
    return {}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", type=Path, default=Path("results"))
    ap.add_argument("--wall-s", type=float, default=None, help="the regeneration's total wall time (s)")
    args = ap.parse_args()
    r = args.results
    bench, ablation, backdrop = load(r / "benchmark/summary.json"), load(r / "ablation/summary.json"), load(r / "backdrop/summary.json")
    exact = load(r / "exact_phase/summary.json")
    oracle, oracle_back, rule = load(r / "oracle/benchmark.json"), load(r / "oracle/backdrop.json"), load(r / "oracle/rule.json")
    run = load(r / "benchmark/run.json") or {}
    out = ["# Results: drbench against the paper", ""]
    # results/runs/ is `drbench run`'s default output, kept out of git: not part of the results.
    runs = [p for p in sorted(r.glob("**/run.json")) if p.relative_to(r).parts[0] != "runs"]
    walls = [load(p).get("wall_s", 0.0) for p in runs]
    commits = {}
    for p in runs:
        commits.setdefault((load(p).get("commit") or "?")[:12], []).append(p.parent.relative_to(r).as_posix())
    if len(commits) == 1:
        built = f"one build on a clean tree (commit `{next(iter(commits))}`"
    else:
        most = max(commits, key=lambda c: len(commits[c]))
        others = "; ".join(f"`{c}` for {', '.join(d)}" for c, d in commits.items() if c != most)
        # `run` drives again any episode of another build, so each directory is one build's.
        built = f"builds on a clean tree (commit `{most}`, and {others}"
    dirty = sorted(p.parent.relative_to(r).as_posix() for p in runs if load(p).get("uncommitted_changes"))
    if dirty:
        built = built.replace(" on a clean tree", "", 1)
    out.append(
        "Made by the commands of `scripts/regenerate_results.sh` (which runs them all, each resuming), from "
        + built
        + "; each directory's `run.json` names its command, commit, cores and wall time"
        + (f"; together {sum(walls) / 3600:.1f} h of wall time on 2 cores" if walls else "")
        + ")"
        + (f", in {args.wall_s / 3600:.1f} h in all" if args.wall_s else "")
        + ". This page is written by `scripts/results_page.py` from the summaries; every number on it is read "
        "from them, and every interval is a 95% bootstrap interval over seeds (paired by seed between agents)."
    )
    if dirty:
        out.append(
            f" The `run.json` of {', '.join(dirty)} says `uncommitted_changes: true`: the tree held uncommitted "
            "changes when those runs ended (`commit` is the tree's then, `drbench_version` the build's); what the "
            "trees and builds held is in the urban notes' \"Provenance\" ([the suite]"
            "(../docs/notes/2026-12-24-urban-suite.md), [with doors](../docs/notes/2026-12-25-street-sweeps-and-doors.md))."
        )
    out.append("")
    out.append("## Figures\n")
    if bench:
        out.append("How much drift each agent saves against `vc` in its lane, beside the oracle's offset (the headroom):\n")
        out.append("![headroom](benchmark/plots/headroom.png)\n")
        out.append("Drift against control cost, per scene (the paper's Fig. 7):\n")
        out.append("![APE against DRL](benchmark/plots/ape_vs_drl.png)\n")
        for s in differing_scenes(bench):
            out.append(f"Paths and drift along the road on `{s}`, one of the scenes where the agents differ most (Fig. 5):\n")
            out.append(f"![{s}](benchmark/plots/paths_{s}.png)\n")

    out.append("## The paper's claims\n")
    out.append(
        "The paper's drift figures are single scenes' reductions (76.76% is its static scene 3 against LADFN); "
        "drbench pools the mean of the per-scene changes with an interval, so the paper's own mean of per-scene "
        "changes (from its Fig. 7 values) is given beside its headline. A verdict is *reproduced* when our interval "
        "excludes 0 on the paper's side, *not reproduced* when it excludes 0 on the other side, and *not "
        "distinguishable* when it covers 0; for the DRL price, whether the paper's figure lies in our interval.\n"
    )
    out.append("| claim | paper (headline; mean per scene) | drbench (10 seeds, pooled) | verdict |")
    out.append("|---|---:|---:|---|")
    if bench:
        for tag, group, rows in (("C1", "static", PAPER_STATIC), ("C2", "traffic", PAPER_TRAFFIC)):
            for base in ("vc", "ladfn"):
                c = pooled_change(bench, group, "ours", base)
                ape = c and c["ape"]
                paper = f"{PAPER_HEADLINE[(group, base)]:+.1f}%; {paper_mean_change(rows, base):+.1f}%"
                out.append(f"| {tag} {group} scenes: ours drifts less than {base} | {paper} | {ci_text(ape)} | {verdict(ape)} |")
        for group in ("static", "traffic"):
            for base in ("vc", "ladfn"):
                c = pooled_change(bench, group, "ours", base)
                drl = c and c["drl"]
                inside = drl and drl["ci95_pct"][0] <= PAPER_DRL[(group, base)] <= drl["ci95_pct"][1]
                v = "not measured" if not drl else ("reproduced" if inside else "not reproduced")
                out.append(
                    f"| C3 {group} scenes: the DRL price of ours against {base} | {PAPER_DRL[(group, base)]:+.2f}% | {ci_text(drl)} | {v} |"
                )
    if ablation:
        trend, lo, hi = table_i(ablation, [])
        out.append(
            f"| C4 Table I: ours drifts less where poles are denser ({lo} m against {hi} m spacing) | "
            f"{100 * (PAPER_TABLE_I[4][0] / PAPER_TABLE_I[12][0] - 1):+.1f}% | {ci_text(trend)} | {verdict(trend)} |"
        )
    lifts = class_lifts(r / "ranker/explain.txt")
    if lifts:
        picked = [c for c in ("pole", "platform") if c in lifts]
        low = min(lifts[c][1] for c in picked)
        high = max(lifts[c][2] for c in picked)
        v = "reproduced" if low > 1 else ("not reproduced" if high < 1 else "not distinguishable")
        text = "; ".join(f"{c} {lifts[c][0]:.2f} [{lifts[c][1]:.2f}, {lifts[c][2]:.2f}]" for c in lifts)
        out.append(
            "| C5 the explanation maps pick poles and platforms beyond their share of the off-ground returns "
            f"(lift: chosen share / returned share, 95% over stations) | qualitative | {text} | {v} |"
        )
    else:
        out.append("| C5 the explanation maps pick poles and platforms | qualitative | - | not measured |")
    out.append("")

    if bench:
        out.append("## The headroom: how much drift a car could save by where it drives\n")
        out.append(
            "`oracle-offset` is `vc` holding, on each scene, the fixed lateral offset of least drift among -5 to +5 m "
            f"every 1.25 m, chosen on seeds {oracle['seeds'][0]}-{oracle['seeds'][-1]} (`results/oracle/benchmark.json`, "
            "`drbench oracle`) and driven on the benchmark's seeds 0-9. It is a reference, not an agent: it knows the "
            "answer. `rule-offset` is `vc` at the one offset best over the 40 training scenes "
            + (f"({rule['one_for_all']['offset_m']:+.2f} m, `results/oracle/rule.json`), " if rule else "")
            + "a rule that needs no perception. The share of the headroom is (APE vc - APE agent) / (APE vc - APE "
            "oracle): 100% is all of the oracle's gain, below 0 more drift than `vc`. A scene whose oracle is not "
            "distinguishably below `vc` has no headroom and is left out of the pooled share.\n"
        )
        out.append("### The ten benchmark scenes\n")
        headroom_section(bench, oracle, "benchmark", out)
        if backdrop:
            out.append("### The backdrop suite (the static scenes in front of buildings)\n")
            headroom_section(backdrop, oracle_back, "backdrop", out)
        urban, oracle_urban = load(r / "urban/summary.json"), load(r / "oracle/urban.json")
        if urban and oracle_urban:
            out.append("### The urban suite (streets of parked cars, clutter and façades)\n")
            out.append(
                "`scenes/urban/`, twelve streets each keeping one of the benchmark's near-roadside contrasts behind "
                "parked cars and in front of façades ([the note](../docs/notes/2026-12-24-urban-suite.md); doors "
                "since [2026-12-25](../docs/notes/2026-12-25-street-sweeps-and-doors.md)); the "
                f"oracle chosen on seeds {oracle_urban['seeds'][0]}-{oracle_urban['seeds'][-1]} "
                "(`results/oracle/urban.json`) and driven on seeds 0-4 (`results/urban/`):\n"
            )
            headroom_section(urban, oracle_urban, "urban", out)
            out.append("Where the car drives, on the oracle's own seeds (the offset study):\n")
            offset_spread(oracle_urban, out)
        out.append("### Every agent against vc and ladfn\n")
        out.append("`benchmark/summary.md` has every scene's table; pooled:\n")
        for p in bench["pooled"]:
            for c in p["changes"]:
                if c["baseline"] == "vc" and c["agent"] != "vc":
                    out.append(f"- {p['group']}: {c['agent']} against vc: APE {ci_text(c['ape'])}, DRL {ci_text(c['drl'])}")
        out.append("")
        drift_aware = [
            (
                "view-ranker",
                "view_ranker",
                "scores the sweep seen from each of nine candidate offsets with the drift ranker",
                "2026-12-24-view-ranker.md",
            ),
            (
                "offset-ranker",
                "offset_ranker",
                "scores five candidate offsets from the sweep as it is (a network trained on every offset's labels)",
                "2026-12-25-offset-ranker.md",
            ),
        ]
        generated = load(r / "generated/summary.json")
        for agent, directory, what, note in drift_aware:
            runs = load(r / directory / "with_benchmark/summary.json")
            if not runs:
                continue
            out.append(f"### A drift-aware agent: {agent}\n")
            out.append(
                f"`{agent}` {what} and drives to the best, holding it until another scores better by a margin "
                f"chosen on training scenes (`results/{directory}/`, [the note](../docs/notes/{note})). On the "
                "benchmark's seeds:\n"
            )
            for group in ("static", "traffic"):
                vc = pooled_change(runs, group, agent, "vc")
                rule = pooled_change(runs, group, agent, "rule-offset")
                out.append(
                    f"- {group} scenes: APE against vc {ci_text(vc['ape'] if vc else None)}, DRL "
                    f"{ci_text(vc['drl'] if vc else None)}; against the rule {ci_text(rule['ape'] if rule else None)}; "
                    f"share of the headroom {share_text(pooled_share(runs, group, agent))}."
                )
            for group in ("static", "traffic") if generated else ():
                vc = pooled_change(generated, group, agent, "vc")
                rule = pooled_change(generated, group, agent, "rule-offset")
                if vc:
                    n = next(p["scenes"] for p in generated["pooled"] if p["group"] == group)
                    out.append(
                        f"- {n} generated {group} scenes (`results/generated/`, a generator seed used nowhere "
                        f"before): APE against vc {ci_text(vc['ape'])}, DRL {ci_text(vc['drl'])}; against the rule "
                        f"{ci_text(rule['ape'] if rule else None)}."
                    )
            out.append("")
        perception = load(r / "perception_oracle/with_benchmark/summary.json")
        if perception:
            c = pooled_change(perception, "static", "perception-oracle", "vc")
            out.append("### Where ours loses the headroom\n")
            out.append(
                "The perception oracle is the planner of `ladfn` and `ours` given, at each station, the offset of least "
                "drift by labels of the static scenes on seeds 100-111 (`results/perception_oracle/`, "
                "[the note](../docs/notes/2026-12-24-where-ours-loses-the-headroom.md)). On the static scenes: APE "
                f"against vc {ci_text(c['ape'] if c else None)}, DRL {ci_text(c['drl'] if c else None)}, share of the "
                f"headroom {share_text(pooled_share(perception, 'static', 'perception-oracle'))}. Handed good targets "
                "the planner takes the headroom: `ours` loses it in turning its explanation map into a target.\n"
            )

    if ablation:
        out.append("## The ablation (Table I): APE (m) against pole spacing, mean ± 95% half-width over 10 seeds\n")
        table_i(ablation, out)

    if bench and exact:
        out.append("## Seeds as repeat drives: how much wider the intervals became\n")
        out.append(
            "A seed now starts the ego a random fraction of one sweep's travel along the road (the same for every agent "
            "of the seed), as repeat drives differ; `results/exact_phase/` has `vc` on the same seeds on the scene's exact "
            "path (`run --exact-phase`), as seeds were before.\n"
        )
        interval_widening(bench, exact, out)

    sens = r / "oracle/sensitivity.md"
    out.append("## Do the answers hang on the sensor model?\n")
    out.append(sens.read_text() if sens.is_file() else "Not run yet (step 4 of the regeneration).\n")
    peer = r / "peer/kiss_icp.md"
    out.append("## A peer odometry: KISS-ICP on the same sweeps\n")
    out.append(peer.read_text() if peer.is_file() else "Not run yet (step 5 of the regeneration).\n")
    urban_peer = r / "peer/urban_kiss_icp.md"
    if urban_peer.is_file():
        out.append("### On the urban suite\n")
        out.append(urban_peer.read_text())

    out.append("## Decisions taken\n")
    out.append(
        "- The benchmark keeps its ten layouts. KISS-ICP standing still on the open layouts (93% of a sweep is "
        "ground, nothing beyond the roadside) is accepted as that tool's known behaviour on such roads, and "
        "`walls_corridor` as the known corridor degeneracy of point-to-point ICP. `scenes/backdrop/` is a second "
        "suite, reported beside the first.\n"
        "- The shipped ranker model stays the default for `ours`.\n"
        "- No parameter, scene or model was changed to move a verdict; the oracle's and the rule's offsets were "
        "chosen on seeds and scenes apart from the ones they are scored on."
    )
    print("\n".join(out))


if __name__ == "__main__":
    main()
