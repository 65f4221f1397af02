# The largest command_timeout_steps the loader accepts: timeout + 1 overflowed
# int in the followers' "is the last leader command recent" test (UBSan).
swarm:
  count: 4
  process_noise_sigma: 0
mission:
  goal: [200, 200, 200]
leader_flocking:
  command_timeout_steps: 2147483647
  announce_expiry_steps: 2147483647
  tree_timeout_steps: 2147483647
  gather_timeout_steps: 2147483647
