# Numbers beyond double and long long: each must be named at its key, not wrap or become inf.
time:
  dt: 1e400
  max_steps: 99999999999999999999
swarm:
  count: 99999999999999999999
  max_speed: -1e400
mission:
  goal: [1e309, 0, 0]
