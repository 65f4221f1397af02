# expect: leader_flocking.eta
swarm:
  count: 4
mission:
  goal: [200, 200, 200]
leader_flocking:
  eta: 0
