# bias_turn: bias_straight's wall and poles along a road that turns 60
# degrees to the left between two straights (tests/odometry.rs, the odometry's fix).
seed: 32
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 25
    - arc: { radius: 50, angle_deg: 60 }
    - straight: 40
ego:
  lane: 1
  run_length: 95
objects:
  - wall: { length: 115, height: 4, pillars: { spacing: 10, width: 0.6, depth: 0.3 } }
    at: { s: 0, d: 10.5 }
  - pole: {}
    row: { side: right, offset: 7.8, start: 3, end: 112, spacing: 6, jitter: 0.4 }
