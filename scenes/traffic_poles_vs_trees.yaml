# traffic_poles_vs_trees: sparse poles on the right against dense trees on
# the left, with traffic on both sides of the ego so that moving to either
# side needs a gap.
seed: 110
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
    row: { side: right, offset: 7.8, start: 6, end: 172, spacing: 9, jitter: 0.8 }
  - platform: {}
    at: { s: 70, d: -8.4 }
  - tree: { foliage_density: 0.9 }
    row: { side: left, offset: 8.5, start: 3, end: 172, spacing: 5, jitter: 0.8, lateral_jitter: 0.5 }
traffic:
  - { lane: 0, start_s: 25, speed: 2.2, start_jitter: 4 }
  - { lane: 2, start_s: 0, speed: 3.8, start_jitter: 4 }
  - { lane: 3, start_s: 160, speed: 4.0, oncoming: true, start_jitter: 8 }
