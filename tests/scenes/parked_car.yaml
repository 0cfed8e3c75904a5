# parked_car: a stopped car in the ego's lane 15 m ahead.
seed: 13
road:
  width: 14
  lanes: 4
  pieces:
    - straight: 60
ego:
  lane: 1
  run_length: 40
  time_limit: 25
traffic:
  - { lane: 1, start_s: 25, speed: 0 }
