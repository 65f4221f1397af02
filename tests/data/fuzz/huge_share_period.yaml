# share_period / dt beyond INT_MAX (found by review of the engine's integer
# conversions): the step count wrapped to a negative int, clamped to 1, so the
# robots shared their state every step instead of once.
controller: sa_flocking
swarm:
  count: 3
  deployment:
    positions: [[0, 0], [1, 0], [2, 0]]
sa_flocking:
  share_period: 1e10
