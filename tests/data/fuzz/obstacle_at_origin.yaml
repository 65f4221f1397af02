# Seen while triaging a fuzz crash: with an obstacle over the origin, the
# defaults mission.goal and swarm.deployment.leader ([0, 0, 0]) were reported
# as inside it, although sa_flocking has no goal and explicit positions replace
# the default leader start. This valid scenario must load (and run).
controller: sa_flocking
world:
  obstacles:
    - circle: {center: [0, 0], radius: 1}
swarm:
  count: 3
  deployment:
    positions: [[5, 0], [5, 1], [5, 2]]
