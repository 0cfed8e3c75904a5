# bias_straight: the benchmark's road (curbs, sidewalks, crown), a wall with
# pillars on the left and poles every 6 m on the right, driven straight at
# constant speed: the odometry's signed end error along the road and in
# height (tests/odometry.rs, the odometry's fix).
seed: 31
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 110
ego:
  lane: 1
  run_length: 80
objects:
  - wall: { length: 110, height: 4, pillars: { spacing: 10, width: 0.6, depth: 0.3 } }
    at: { s: 0, d: 10.5 }
  - pole: {}
    row: { side: right, offset: 7.8, start: 3, end: 108, spacing: 6, jitter: 0.4 }
