# expect: swarm.count
time:
  dt: -1
swarm:
  count: 1
  max_speed: fast
mission:
  goal: [200, 200]
leader_flocking:
  eta: 2
  epsilon: 0
