# expect: mission.goal
controller: leader_flocking
swarm:
  count: 4
