# expect: mission.goal
swarm:
  count: 4
mission:
  goal: 200
