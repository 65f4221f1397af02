# expect: swarm.count
swarm:
  count: 1
mission:
  goal: [200, 200, 200]
