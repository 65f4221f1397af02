# expect: malformed.yaml:5:
name: malformed
swarm:
  count: 4
  max_speed: 3.0: 2.0
mission:
  goal: [200, 200, 200]
