# open_road: the benchmark's road (curbs, sidewalks) and nothing beside it:
# only the ground constrains the odometry (z, roll, pitch), for the
# odometry study (docs/odometry-study.md), not the benchmark.
seed: 201
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 175
ego:
  lane: 1
  run_length: 150
