# Found by fuzz_scenario (campaign of 2026-12-24): a leader_flocking
# announce_expiry_steps of 2147483447 (accepted: any int >= 1) overflowed int
# in 2 * expiry + 4, the convergecast's stall and the followers' detach
# patience (UBSan) once a follower is without a parent (here with process
# noise on: max_command_timeout.yaml, without it, never gets there).
swarm:
  count: 4
  process_noise_sigma: 1
mission:
  goal: [200, 200, 200]
leader_flocking:
  command_timeout_steps: 2147483647
  announce_expiry_steps: 2147483447
  tree_timeout_steps: 2147483647
  gather_timeout_steps: 2147483647
