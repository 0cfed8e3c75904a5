# traffic_overtake: a slow vehicle ahead in the ego's lane must be passed or
# followed; dense poles on the left, trees on the right.
seed: 108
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
    row: { side: left, offset: 7.8, start: 4, end: 172, spacing: 5, jitter: 0.5 }
  - tree: { foliage_density: 0.9 }
    row: { side: right, offset: 8.5, start: 3, end: 172, spacing: 6, jitter: 0.8, lateral_jitter: 0.5 }
traffic:
  - { lane: 1, start_s: 30, speed: 1.5, start_jitter: 4 }
  - { lane: 2, start_s: 90, speed: 1.2, start_jitter: 6 }
