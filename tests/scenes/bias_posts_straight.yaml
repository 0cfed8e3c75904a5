# bias_posts_straight: bias_straight.yaml with square posts (0.3 m, 4 m high,
# flat faces) where it has round poles: the odometry's signed end error
# along the road without the round objects' view-dependent faces
# (tests/odometry.rs, the odometry's fix).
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
  - building: { length: 0.3, depth: 0.3, height: 4.0 }
    row: { side: right, offset: 7.8, start: 3, end: 108, spacing: 6, jitter: 0.4 }
