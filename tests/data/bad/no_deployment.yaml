# expect: swarm.deployment
# Valid to load, but a connected start cannot be drawn: followers are scattered
# over a 100 m cube while a link needs them within 1 mm of each other.
seed: 7
swarm:
  count: 5
  deployment:
    follower_half_width: 50
    max_redraws: 5
mission:
  goal: [200, 200, 200]
leader_flocking:
  follower_range: 0.001
