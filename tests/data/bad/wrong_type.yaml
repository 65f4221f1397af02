# expect: time.dt
time:
  dt: abc
swarm:
  count: 4
mission:
  goal: [200, 200, 200]
