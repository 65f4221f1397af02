# expect: leader_flocking.etta
swarm:
  count: 4
mission:
  goal: [200, 200, 200]
leader_flocking:
  etta: 0.5
