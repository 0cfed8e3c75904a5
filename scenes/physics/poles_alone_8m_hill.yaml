# poles_alone_8m_hill: poles_alone_8m (the same seed, row and drive) over a
# hill: level, then 4% up, then 4% down, joined by vertical curves. Set
# against poles_alone_8m, it asks what a grade does to the drift.
seed: 208
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 40
    - straight: { length: 65, grade: 0.04 }
    - straight: { length: 70, grade: -0.04 }
ego:
  lane: 1
  run_length: 150
objects:
  - pole: {}
    row: { side: left, offset: 7.8, start: 4, end: 172, spacing: 8, jitter: 0.3 }
