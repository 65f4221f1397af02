# expect: controller
controller: leader_flock
swarm:
  count: 4
mission:
  goal: [200, 200, 200]
