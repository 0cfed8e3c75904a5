# overtake: a slower car ahead in the ego's lane, another coming in the
# next lane and one oncoming, poles on both sides; for closed-loop planner tests.
seed: 14
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 40
    - arc: { radius: 60, angle_deg: 30 }
    - straight: 30
ego:
  lane: 1
  run_length: 80
objects:
  - pole: {}
    row: { side: left, offset: 7.8, start: 0, end: 95, spacing: 6 }
  - pole: {}
    row: { side: right, offset: 7.8, start: 3, end: 95, spacing: 6 }
traffic:
  - { lane: 1, start_s: 20, speed: 2.0 }
  - { lane: 2, start_s: -5, speed: 4.0 }
  - { lane: 3, start_s: 90, speed: 3.0, oncoming: true }
