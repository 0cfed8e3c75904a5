# poles_rows: dense poles on both sides, the same road as corridor.yaml.
seed: 22
road:
  width: 14
  lanes: 4
  sidewalk_width: 0
  curb_height: 0
  pieces:
    - straight: 70
ego:
  lane: 1
  run_length: 45
objects:
  - pole: {}
    row: { side: left, offset: 8, start: 0, end: 70, spacing: 4, jitter: 0.5 }
  - pole: {}
    row: { side: right, offset: 8, start: 0, end: 70, spacing: 4, jitter: 0.5 }
