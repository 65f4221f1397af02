# expect: leader_flocking.leader_range
swarm:
  count: 4
mission:
  goal: [200, 200, 200]
leader_flocking:
  follower_range: 10
  leader_range: 10
