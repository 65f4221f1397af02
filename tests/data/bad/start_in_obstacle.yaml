# expect: swarm.deployment.leader
world:
  obstacles:
    - box: {min: [-5, -5, -5], max: [5, 5, 5]}
swarm:
  count: 4
mission:
  goal: [200, 200, 200]
