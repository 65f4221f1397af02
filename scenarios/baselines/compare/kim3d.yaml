# Shared world (a) of `flocksim compare` (docs/comparison.md): Kim's 3D world
# to a goal, from scenarios/kim2023/scenario1.yaml (Kim 2023 simulation 1,
# docs/method-b.md §B.7). The start is written out (the draw of scenario1 for seed 1) so
# every method starts from the same positions whatever its link range; the
# last robot is the leader of a leader-based method. 3D: planar methods do not
# run here (their row says so).
name: compare-kim3d
description: "compare world (a): Kim's 3D sphere field, N=10, goal (200,200,200), 600 s"
controller: leader_flocking
seed: 1
time:
  dt: 1.0                 # s (leader_flocking's; each method brings its own dt)
  max_steps: 600          # the world's horizon: 600 s, whatever the method's dt
world:
  obstacles:
    - sphere: {center: [75, 75, 75], radius: 25}
    - sphere: {center: [140, 130, 150], radius: 18}
    - sphere: {center: [60, 140, 90], radius: 20}
swarm:
  count: 10
  body_radius: 0.5        # m, fixed by the world
  deployment:
    position_jitter: [0.5, 0.5, 0.5]   # m per axis, drawn per run: every method gets the same start for a seed
    positions: [[3.38, -2.27, 1.22], [-4.00, -3.04, 3.84], [-0.20, -4.97, 0.14], [-1.97, -3.95, -4.60],
                [-4.97, 1.90, -0.37], [0.86, -1.55, -1.08], [0.66, -0.30, 3.61], [4.30, -0.28, 3.84],
                [4.15, -4.46, -1.63], [0, 0, 0]]
mission:
  goal: [200, 200, 200]
  goal_tolerance: 3.0     # m: the leader, or a leaderless swarm's centroid
  stall_timeout: 300      # s
# `flocksim run` of this file runs Kim's method with these parameters; compare
# replaces the section by each method's defaults plus its compare: entry below.
# These stay Kim's scenario-1 ranges, not the tuned entry: tests/test_method_b_claims.cpp
# measures Kim's method on them.
leader_flocking:
  follower_range: 10
  leader_range: 20
  sonar_range: 40
compare:
  # tune: flocksim tune scenarios/baselines/compare/kim3d.yaml --method leader_flocking --param
  #    leader_flocking.follower_range=6:15 --param leader_flocking.leader_range=16:30 --param
  #    leader_flocking.sonar_range=40:80 --set leader_flocking.follower_range=10 --set
  #    leader_flocking.leader_range=20 --set leader_flocking.sonar_range=40 --budget 80 --runs 10 --holdout 20
  #    --seed 1 (scripts/tune_worlds.sh)
  # tune: default objective: start 0.549, best 0.708 (trial 15); held out (20 runs): start 0.408, best 0.54
  leader_flocking: {leader_flocking.follower_range: 15, leader_flocking.leader_range: 16,
                    leader_flocking.sonar_range: 40}
  # The baselines (docs/comparison.md): the world's speed (3 m/s) and an
  # acceleration limit; each navigates to the goal its own way.
  # tune: flocksim tune scenarios/baselines/compare/kim3d.yaml --method olfati_saber --param
  #    olfati_saber.c1_gamma=0.5:20:log --param olfati_saber.c1_alpha=0.3:30:log --param
  #    olfati_saber.c1_beta=2:200:log --set olfati_saber.c1_gamma=5 --set olfati_saber.c1_alpha=3 --set
  #    olfati_saber.c1_beta=20 --budget 80 --runs 10 --holdout 20 --seed 1 (scripts/tune_worlds.sh)
  # tune: default objective: start 0.295, best 0.512 (trial 71); held out (20 runs): start 0.22, best 0.383
  olfati_saber: {swarm.max_speed: 3.0, swarm.max_acceleration: 2.0, olfati_saber.c1_gamma: 14.2772,
                 olfati_saber.c1_alpha: 7.93822, olfati_saber.c1_beta: 85.1271}
  # tune: flocksim tune scenarios/baselines/compare/kim3d.yaml --method reynolds --param
  #    reynolds.look_ahead=1:12:log --param reynolds.avoid_margin=0.2:3:log --param reynolds.scale=1:6 --param
  #    reynolds.w_sep=0.5:5 --set reynolds.look_ahead=2 --set reynolds.avoid_margin=0.5 --set reynolds.scale=2
  #    --set reynolds.w_sep=1.5 --set swarm.ideal_sensor_range=40 --budget 80 --runs 10 --holdout 20 --seed 1
  #    (scripts/tune_worlds.sh)
  # tune: default objective: start 4.42e-05, best 0.682 (trial 59); held out (20 runs): start 4.38e-05, best
  #    0.513
  reynolds: {reynolds.migration: goal, reynolds.w_mig: 1.0, reynolds.scale: 5.97069, swarm.max_speed: 3.0,
             swarm.ideal_sensor_range: 40, swarm.max_acceleration: 2.0, reynolds.look_ahead: 4.67971,
             reynolds.avoid_margin: 3, reynolds.w_sep: 0.935621}
  vicsek: {}
  # tune: flocksim tune scenarios/baselines/compare/kim3d.yaml --method vasarhelyi --param
  #    vasarhelyi.p_rep=0.01:2:log --param vasarhelyi.r0_rep=1:10 --param vasarhelyi.c_frict=0.01:1:log --set
  #    vasarhelyi.attraction=on --set vasarhelyi.p_rep=0.03 --set vasarhelyi.r0_rep=10 --set
  #    vasarhelyi.c_frict=0.05 --budget 80 --runs 10 --holdout 20 --seed 1 (scripts/tune_worlds.sh)
  # tune: default objective: start 0.00863, best 0.628 (trial 74); held out (20 runs): start 0.00832, best 0.467
  vasarhelyi: {vasarhelyi.propulsion: goal, vasarhelyi.v_flock: 3.0, swarm.max_speed: 3.5,
               vasarhelyi.attraction: on, vasarhelyi.p_rep: 2, vasarhelyi.r0_rep: 7.94765,
               vasarhelyi.c_frict: 0.0232841}
