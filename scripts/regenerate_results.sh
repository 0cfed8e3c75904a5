#!/usr/bin/env bash
# Regenerates all of results/ from one build, on a clean tree (each run.json
# says whether it was): the oracles, the four suites, the exact-path
# comparison, the sensor check, the peer odometry, and the results page.
#
#   cargo build --release && scripts/regenerate_results.sh
#
# DRBENCH=path/to/drbench uses another binary. Every step resumes: run again
# after an interruption and only the unfinished episodes are driven. The
# total wall time on 2 cores is on the results page (results/README.md).
# The peer-odometry step needs `pip install kiss-icp` (scripts/peer_kiss_icp.py).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${DRBENCH:-target/release/drbench}
BENCH=(scenes/*.yaml)
STATIC=(scenes/alternating_sides.yaml scenes/dense_one_side.yaml scenes/poles_platforms_dense_vs_trees.yaml
        scenes/poles_sparse_vs_trees.yaml scenes/walls_corridor.yaml)
TRAIN=(scenes/train/*.yaml scenes/train_open/*.yaml)
start=$(date +%s)
step() { echo "== $* ($(( $(date +%s) - start )) s)"; }

step "1. the oracles: vc at -5..+5 m every 1.25 m, seeds 100-104 (the rule: seeds 100-101 on the 40 training scenes)"
"$BIN" oracle "${BENCH[@]}" --out results/oracle/benchmark.json
"$BIN" oracle scenes/backdrop/*.yaml --out results/oracle/backdrop.json
"$BIN" oracle "${TRAIN[@]}" --seeds 2 --one-for-all --out results/oracle/rule.json

step "2. the suites, on seeds 0-9 (backdrop 0-4)"
REFS=(--reference oracle-offset=results/oracle/benchmark.json --reference rule-offset=results/oracle/rule.json)
"$BIN" run "${BENCH[@]}" --agents vc,ladfn,ours,oracle-offset,rule-offset "${REFS[@]}" --seeds 10 --out results/benchmark
"$BIN" run scenes/ablation/*.yaml --agents vc,ladfn,ours --seeds 10 --out results/ablation
BACK=(--reference oracle-offset=results/oracle/backdrop.json --reference rule-offset=results/oracle/rule.json)
"$BIN" run scenes/backdrop/*.yaml --agents vc,ladfn,ours,oracle-offset,rule-offset "${BACK[@]}" --seeds 5 --out results/backdrop

step "3. the same seeds on the exact path: how much the repeat drives widen the intervals"
"$BIN" run "${BENCH[@]}" --agents vc --seeds 10 --exact-phase --out results/exact_phase

step "4. does the oracle's choice hang on the sensor model? (the static scenes, seeds 100-101)"
for variant in half-noise double-noise carla-dropoff; do
    "$BIN" oracle "${STATIC[@]}" --seeds 2 --sensor "$variant" --out "results/oracle/sensor_$variant.json"
done
python3 scripts/oracle_sensitivity.py results/oracle/benchmark.json results/oracle/sensor_*.json \
    > results/oracle/sensitivity.md

step "5. a peer odometry: KISS-ICP on vc's sweeps, 3 seeds per scene"
"$BIN" run "${BENCH[@]}" scenes/backdrop/*.yaml --agents vc --seeds 3 --save-scans --out results/peer/runs
python3 scripts/peer_kiss_icp.py results/peer/runs --agent vc --json results/peer/kiss_icp.json \
    > results/peer/kiss_icp.md
"$BIN" run scenes/urban/*.yaml --agents vc --seeds 3 --save-scans --out results/peer/urban_runs
python3 scripts/peer_kiss_icp.py results/peer/urban_runs --agent vc --json results/peer/urban_kiss_icp.json \
    > results/peer/urban_kiss_icp.md

step "6. what the explanation maps pick (claim C5): one seed of every offset on the benchmark scenes"
"$BIN" dataset "${BENCH[@]}" --seeds 1 --out data/bench_images
{ echo "# $("$BIN" --version), the commands:"
  echo "#   drbench dataset scenes/*.yaml --seeds 1 --out data/bench_images"
  echo "#   drbench explain data/bench_images --out results/ranker"; echo
  "$BIN" explain data/bench_images --out results/ranker; } > results/ranker/explain.txt

step "7. where ours loses the headroom: the perception oracle on the static scenes"
# The labels: the static scenes at the oracle's offsets on seeds 100-111 (3.5 GB, not committed).
"$BIN" dataset "${STATIC[@]}" --offsets=-5,-3.75,-2.5,-1.25,0,1.25,2.5,3.75,5 --seeds 12 --first-seed 100 \
    --out data/static12
"$BIN" run "${STATIC[@]}" --agents perception-oracle --reference perception-oracle=data/static12 --seeds 10 \
    --out results/perception_oracle
"$BIN" report results/benchmark results/perception_oracle --out results/perception_oracle/with_benchmark
python3 scripts/perception_diagnosis.py data/static12 results/benchmark results/perception_oracle \
    --agents vc,ladfn,ours,oracle-offset,perception-oracle > results/perception_oracle/regret.csv

step "8. the drift-aware agents on the benchmark's seeds, and on ten scenes of a generator seed used nowhere before"
for agent in view-ranker offset-ranker; do
    dir="results/${agent//-/_}"
    "$BIN" run "${BENCH[@]}" --agents "$agent" --seeds 10 --out "$dir"
    "$BIN" report results/benchmark "$dir" --baseline vc,rule-offset --out "$dir/with_benchmark"
done
"$BIN" scenes generate --n 10 --seed 2412 --out results/generated/scenes
"$BIN" run results/generated/scenes/*.yaml --agents vc,view-ranker,offset-ranker,rule-offset \
    --reference rule-offset=results/oracle/rule.json --seeds 10 --out results/generated
"$BIN" report results/generated --baseline vc,rule-offset

step "9. the urban suite: the oracle on seeds 100-104 and its headroom on seeds 0-4"
"$BIN" oracle scenes/urban/*.yaml --out results/oracle/urban.json
"$BIN" run scenes/urban/*.yaml --agents vc,oracle-offset --reference oracle-offset=results/oracle/urban.json \
    --seeds 5 --out results/urban

step "10. the results page"
python3 scripts/results_page.py --wall-s $(( $(date +%s) - start )) > results/README.md
step "done"
