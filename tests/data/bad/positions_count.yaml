# expect: swarm.deployment.positions
swarm:
  count: 4
  deployment:
    positions: [[1, 0, 0], [0, 0, 0]]
mission:
  goal: [200, 200, 200]
