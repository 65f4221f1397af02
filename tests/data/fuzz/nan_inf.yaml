# YAML's .nan and .inf and the strtod spellings nan and inf are not finite numbers.
swarm:
  count: 4
  max_speed: .nan
  body_radius: nan
  process_noise_sigma: .inf
mission:
  goal: [-inf, 0, 0]
leader_flocking:
  follower_range: -.inf
