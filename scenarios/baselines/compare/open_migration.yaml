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
# `flocksim run` of this file: Kim's method at Kim's ranges (tests/test_method_b_claims.cpp
# measures it on them); compare runs each method at its tuned entry below.
leader_flocking:
  follower_range: 10
  leader_range: 20
compare:
  # tune: flocksim tune scenarios/baselines/compare/open_migration.yaml --method leader_flocking --param
  #    leader_flocking.follower_range=6:15 --param leader_flocking.leader_range=16:30 --set
  #    leader_flocking.follower_range=10 --set leader_flocking.leader_range=20 --budget 80 --runs 10 --holdout
  #    20 --seed 1 (scripts/tune_worlds.sh)
  # tune: default objective: start 0.522, best 0.789 (trial 27); held out (20 runs): start 0.5, best 0.651
  leader_flocking: {leader_flocking.follower_range: 13.0062, leader_flocking.leader_range: 16}
  # The baselines (docs/comparison.md): the world's speed (3 m/s) and an
  # acceleration limit; each navigates to the goal its own way.
  # tune: flocksim tune scenarios/baselines/compare/open_migration.yaml --method olfati_saber --param
  #    olfati_saber.c1_gamma=0.5:20:log --param olfati_saber.c1_alpha=0.3:30:log --set olfati_saber.c1_gamma=5
  #    --set olfati_saber.c1_alpha=3 --budget 80 --runs 10 --holdout 20 --seed 1 (scripts/tune_worlds.sh)
  # tune: default objective: start 0.555, best 0.787 (trial 74); held out (20 runs): start 0.514, best 0.726
  olfati_saber: {swarm.max_speed: 3.0, swarm.max_acceleration: 2.0, olfati_saber.c1_gamma: 20,
                 olfati_saber.c1_alpha: 1.45698}
  # tune: flocksim tune scenarios/baselines/compare/open_migration.yaml --method reynolds --param
  #    reynolds.scale=1:6 --param reynolds.w_sep=0.5:5 --param reynolds.w_coh=0.2:3 --set reynolds.scale=2 --set
  #    reynolds.w_sep=1.5 --set reynolds.w_coh=1 --budget 80 --runs 10 --holdout 20 --seed 1
  #    (scripts/tune_worlds.sh)
  # tune: default objective: start 0.00554, best 0.804 (trial 62); held out (20 runs): start 0.00527, best 0.74
  reynolds: {reynolds.migration: goal, reynolds.w_mig: 1.0, reynolds.scale: 4.3708, swarm.max_speed: 3.0,
             swarm.ideal_sensor_range: 8.0, swarm.max_acceleration: 2.0, reynolds.w_sep: 2.94894,
             reynolds.w_coh: 0.2}
  vicsek: {}
  # tune: flocksim tune scenarios/baselines/compare/open_migration.yaml --method vasarhelyi --param
  #    vasarhelyi.p_rep=0.01:2:log --param vasarhelyi.r0_rep=1:10 --param vasarhelyi.c_frict=0.01:1:log --set
  #    vasarhelyi.attraction=on --set vasarhelyi.p_rep=0.03 --set vasarhelyi.r0_rep=10 --set
  #    vasarhelyi.c_frict=0.05 --budget 80 --runs 10 --holdout 20 --seed 1 (scripts/tune_worlds.sh)
  # tune: default objective: start 0.00911, best 0.848 (trial 76); held out (20 runs): start 0.00838, best 0.782
  vasarhelyi: {vasarhelyi.propulsion: goal, vasarhelyi.v_flock: 3.0, swarm.max_speed: 3.5,
               vasarhelyi.attraction: on, vasarhelyi.p_rep: 0.383524, vasarhelyi.r0_rep: 6.6509,
               vasarhelyi.c_frict: 0.535463}
