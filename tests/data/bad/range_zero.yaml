# expect: leader_flocking.follower_range
swarm:
  count: 4
mission:
  goal: [200, 200, 200]
leader_flocking:
  follower_range: 0
