# poles_sparse_vs_trees: a sparse row of poles and two bus stops on the left
# against dense trees with porous canopies on the right. Many canopy returns
# look like sharp edges to LOAM, yet they do not repeat from scan to scan:
# an edge count prefers the trees, the drift may not.
seed: 103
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
    row: { side: left, offset: 7.8, start: 6, end: 172, spacing: 12, jitter: 0.8 }
  - platform: {}
    at: { s: 45, d: 8.4 }
  - platform: {}
    at: { s: 115, d: 8.4 }
  - tree: { foliage_density: 0.9 }
    row: { side: right, offset: 8.5, start: 3, end: 172, spacing: 5, jitter: 0.8, lateral_jitter: 0.5 }
