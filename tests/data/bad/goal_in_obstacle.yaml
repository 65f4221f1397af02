# expect: mission.goal
world:
  obstacles:
    - sphere: {center: [100, 100, 100], radius: 25}
swarm:
  count: 4
mission:
  goal: [110, 100, 100]
