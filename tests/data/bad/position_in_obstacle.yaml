# expect: swarm.deployment.positions[1]
world:
  obstacles:
    - sphere: {center: [0, 10, 0], radius: 3}
swarm:
  count: 3
  deployment:
    positions:
      - [0, -4, 0]
      - [0, 9, 0]
      - [0, 0, 0]
mission:
  goal: [200, 200, 200]
