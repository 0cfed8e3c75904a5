# walls_corridor: long walls on both sides, almost planar (shallow pillars
# far apart), a weakly constrained corridor in which translation along the
# road is barely observable; a row of poles on the right is the only
# strong longitudinal constraint.
seed: 105
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 175
ego:
  lane: 1
  run_length: 150
objects:
  - wall: { length: 170, height: 4, pillars: { spacing: 25, width: 0.6, depth: 0.15 } }
    at: { s: 0, d: 10.5 }
  - wall: { length: 170, height: 4, recesses: { spacing: 40, width: 3.0, depth: 0.6 } }
    at: { s: 0, d: -10.5 }
  - pole: {}
    row: { side: right, offset: 7.8, start: 6, end: 172, spacing: 7, jitter: 0.5 }
