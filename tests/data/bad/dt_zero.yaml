# expect: time.dt
time:
  dt: 0
swarm:
  count: 4
mission:
  goal: [200, 200, 200]
