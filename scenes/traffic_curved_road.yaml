# traffic_curved_road: a road bending left then right, poles on the outside
# of the first bend, trees on its inside, and traffic in the neighbouring
# lanes that the ego must not hit while it chases features.
seed: 106
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 40
    - arc: { radius: 60, angle_deg: 45 }
    - straight: 20
    - arc: { radius: 70, angle_deg: -40 }
    - straight: 45
ego:
  lane: 1
  run_length: 150
objects:
  - pole: {}
    row: { side: right, offset: 7.8, start: 4, end: 170, spacing: 6, jitter: 0.5 }
  - tree: {}
    row: { side: left, offset: 9.0, start: 4, end: 170, spacing: 6, jitter: 1.0, lateral_jitter: 0.4 }
  - platform: {}
    at: { s: 90, d: -8.4 }
traffic:
  - { lane: 2, start_s: 10, speed: 4.5, start_jitter: 3 }
  - { lane: 3, start_s: 150, speed: 4.0, oncoming: true, start_jitter: 5 }
  - { lane: 0, start_s: 40, speed: 2.0, start_jitter: 4 }
