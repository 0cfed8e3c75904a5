# poles_left: dense poles on the left only, bare sidewalk on the right; the
# side an edge counter must choose is obvious.
seed: 15
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 70
ego:
  lane: 1
  run_length: 40
objects:
  - pole: {}
    row: { side: left, offset: 7.8, start: 0, end: 70, spacing: 3, jitter: 0.3 }
