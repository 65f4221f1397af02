# The smallest valid scenario: every other key takes its documented default.
swarm:
  count: 4
mission:
  goal: [200, 200, 200]
