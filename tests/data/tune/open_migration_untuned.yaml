# A frozen copy of scenarios/baselines/compare/open_migration.yaml with its compare:
# entries as they were before scripts/tune_worlds.sh tuned them: the tune tests
# (tests/test_tune.cpp, tests/test_mpi.cpp) start Vásárhelyi from SwarmLab's
# untuned repulsion on purpose, whatever the shipped world's tuned entry is.
# Shared world (c) of `flocksim compare` (docs/comparison.md): open-space
# migration to a far goal. 3D, no obstacles: twelve robots (the start drawn
# once as in Kim's scenarios and written out) travel 300 m to the goal. What
# is measured is how the flock travels: success (the leader, or a leaderless
# swarm's centroid, at the goal), time, and how close robots come to each
# other on the way. Planar methods do not run here; cheng2d.yaml is the 2D world.
name: compare-open-migration
description: "compare world (c): open 3D migration, N=12, goal 300 m away, 600 s"
controller: leader_flocking
seed: 1
time:
  dt: 1.0
  max_steps: 600          # the world's horizon: 600 s
swarm:
  count: 12
  body_radius: 0.5        # m, fixed by the world
  deployment:
    position_jitter: [0.5, 0.5, 0.5]   # m per axis, drawn per run: every method gets the same start for a seed
    positions: [[-3.54, -2.27, 2.79], [-4.29, 1.30, -3.79], [-4.32, 4.13, -2.47], [-1.88, 1.90, -4.31],
                [2.63, -0.58, 4.18], [1.78, -2.86, -3.51], [0.81, -2.59, 1.16], [-2.78, 2.56, -1.79],
                [0.96, -4.98, -1.19], [1.68, 0.22, 2.13], [3.13, -3.89, -1.94], [0, 0, 0]]
mission:
  goal: [300, 0, 0]
  goal_tolerance: 3.0     # m
  stall_timeout: 300      # s
leader_flocking:
  follower_range: 10
  leader_range: 20
compare:
  leader_flocking: {leader_flocking.follower_range: 10, leader_flocking.leader_range: 20}
  # The baselines (docs/comparison.md): the world's speed (3 m/s) and an
  # acceleration limit; each navigates to the goal its own way.
  olfati_saber: {swarm.max_speed: 3.0, swarm.max_acceleration: 2.0}
  reynolds: {reynolds.migration: goal, reynolds.w_mig: 1.0, reynolds.scale: 2.0, swarm.max_speed: 3.0, swarm.ideal_sensor_range: 8.0,
             swarm.max_acceleration: 2.0}
  vicsek: {}
  vasarhelyi: {vasarhelyi.propulsion: goal, vasarhelyi.v_flock: 3.0, swarm.max_speed: 3.5}
