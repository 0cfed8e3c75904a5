# boxes_no_curbs: boxes_only without curbs and sidewalks (docs/odometry-study.md,
# experiment 5): square pillars (1 m buildings)
# every 8 m on both sides: flat faces and sharp corners that look the same
# from any side, for the odometry study (docs/odometry-study.md).
seed: 203
road:
  width: 14
  lanes: 4
  curb_height: 0
  sidewalk_width: 0
  pieces:
    - straight: 175
ego:
  lane: 1
  run_length: 150
objects:
  - building: { length: 1.0, depth: 1.0, height: 3.0 }
    row: { side: left, offset: 8.0, start: 4, end: 172, spacing: 8, jitter: 0.5 }
  - building: { length: 1.0, depth: 1.0, height: 3.0 }
    row: { side: right, offset: 8.0, start: 8, end: 172, spacing: 8, jitter: 0.5 }
