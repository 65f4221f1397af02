# expect: swarm.process_noise_sigma
swarm:
  count: 4
  process_noise_sigma: -0.5
mission:
  goal: [200, 200, 200]
