# expect: leader_flocking.sonar_range
swarm:
  count: 4
mission:
  goal: [200, 200, 200]
leader_flocking:
  sonar_range: 24
