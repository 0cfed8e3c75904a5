# poles_only: poles every 4 m on both sides and nothing else: thin vertical
# cylinders whose visible face turns with the sensor, for the odometry
# study (docs/odometry-study.md), not the benchmark.
seed: 202
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 175
ego:
  lane: 1
  run_length: 150
objects:
  - pole: {}
    row: { side: left, offset: 7.8, start: 4, end: 172, spacing: 4, jitter: 0.4 }
  - pole: {}
    row: { side: right, offset: 7.8, start: 6, end: 172, spacing: 4, jitter: 0.4 }
