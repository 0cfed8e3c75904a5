# walls_only: structured walls on both sides (pillars, recesses), no poles,
# for the odometry study (docs/odometry-study.md), not the benchmark.
seed: 204
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 175
ego:
  lane: 1
  run_length: 150
objects:
  - wall: { length: 170, height: 4, pillars: { spacing: 10, width: 0.6, depth: 0.3 } }
    at: { s: 0, d: 10.5 }
  - wall: { length: 170, height: 4, recesses: { spacing: 12, width: 3.0, depth: 0.6 } }
    at: { s: 0, d: -10.5 }
