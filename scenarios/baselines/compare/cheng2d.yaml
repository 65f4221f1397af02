# Shared world (b) of `flocksim compare` (docs/comparison.md): Cheng & Wang's
# 2D obstacle field with a goal, from scenarios/cheng2020/migration.yaml (five
# AmigoBots, the denser field of squares, hexagons, triangles and circles).
# The goal sits beyond the field on the c-agent's line; a leaderless method
# reaches it when its centroid is within goal_tolerance. 2D: every method
# moves in the plane (compare writes swarm.planar for 3D methods).
name: compare-cheng2d
description: "compare world (b): Cheng & Wang's 2D obstacle field, N=5, goal (14, 0), 600 s"
controller: sa_flocking
seed: 1
time:
  dt: 0.5                 # s (sa_flocking's control period; each method brings its own dt)
  max_steps: 1200         # the world's horizon: 600 s
world:
  obstacles:
    - regular_polygon: {center: [3.0, 2.4], circumradius: 0.5, sides: 4, rotation_deg: 45}
    - regular_polygon: {center: [3.4, -2.4], circumradius: 0.5, sides: 6, rotation_deg: 0}
    - circle: {center: [6.0, 2.6], radius: 0.4}
    - regular_polygon: {center: [6.5, -2.6], circumradius: 0.5, sides: 3, rotation_deg: 90}
    - regular_polygon: {center: [9.0, 2.3], circumradius: 0.5, sides: 3, rotation_deg: -90}
    - regular_polygon: {center: [9.5, -2.2], circumradius: 0.45, sides: 6, rotation_deg: 30}
    - regular_polygon: {center: [12.0, 2.4], circumradius: 0.45, sides: 4, rotation_deg: 0}
swarm:
  count: 5
  kinematics: unicycle    # kept for methods that can drive it, else the method's own
  body_radius: 0.165      # AmigoBot, m, fixed by the world
  deployment:
    position_jitter: [0.15, 0.15]   # m per axis, drawn per run: every method gets the same start for a seed
    positions: [[0, 2], [0, 1], [0, 0], [0, -1], [0, -2]]
    heading_deg: 0
mission:
  goal: [14, 0]
  goal_tolerance: 0.5     # m
  stall_timeout: 300      # s
sa_flocking:             # `flocksim run` of this file: the tuned compare entry below
  desired_spacing: 1.5
  obstacle_range: 0.492405
  proposal: symmetric
  c_agent: {speed: 0.0478346, heading_deg: 0, start: [0, 0], gain: 1.0}
compare:
  # Cheng & Wang's flock has no goal of its own: the c-agent (docs/method-a.md §A.5) leads
  # it along +x to the goal, as in migration.yaml.
  # tune: flocksim tune scenarios/baselines/compare/cheng2d.yaml --method sa_flocking --param
  #    sa_flocking.c_agent.speed=0.015:0.05 --param sa_flocking.desired_spacing=0.6:1.5 --param
  #    sa_flocking.obstacle_range=0.4:1.5 --set sa_flocking.c_agent.speed=0.03 --set
  #    sa_flocking.desired_spacing=1 --set sa_flocking.obstacle_range=1 --budget 80 --runs 10 --holdout 20
  #    --seed 1 (scripts/tune_worlds.sh)
  # tune: default objective: start 0.265, best 0.448 (trial 36); held out (20 runs): start 0.25, best 0.394
  sa_flocking: {sa_flocking.desired_spacing: 1.5, sa_flocking.proposal: symmetric,
                sa_flocking.c_agent: {speed: 0.0466172, heading_deg: 0, start: [0, 0], gain: 1.0},
                sa_flocking.obstacle_range: 0.494661}
  # Kim's leader senses 40 m of sonar in a 3D sea; here the leader is the last
  # robot and its ranges are cut to the field's scale.
  # Its separation (docs/method-b.md §11) keeps 0.6 m between centres: two bodies and a margin.
  # tune: flocksim tune scenarios/baselines/compare/cheng2d.yaml --method leader_flocking --param
  #    leader_flocking.follower_range=1.5:3.5 --param leader_flocking.leader_range=3.6:8 --param
  #    leader_flocking.sonar_range=10:20 --set swarm.max_speed=0.1 --set swarm.leader_max_speed=0.1 --set
  #    leader_flocking.follower_range=3 --set leader_flocking.leader_range=4 --set
  #    leader_flocking.sonar_range=10 --budget 80 --runs 10 --holdout 20 --seed 1 (scripts/tune_worlds.sh)
  # tune: default objective: start 3.76e-06, best 6.24e-06 (trial 75); held out (20 runs): start 5.69e-06, best
  #    7.29e-06
  leader_flocking: {leader_flocking.follower_range: 1.63589, leader_flocking.leader_range: 5.87454,
                    leader_flocking.sonar_range: 20, leader_flocking.separation: {distance: 0.6},
                    swarm.max_speed: 0.1, swarm.leader_max_speed: 0.1}
  # The baselines at the AmigoBots' scale (docs/comparison.md): spacing 1 m,
  # 0.1 m/s (twice Cheng & Wang's v_max), distances scaled by 1/7 (Olfati-Saber)
  # or 1/25 (Vásárhelyi's repulsion and friction ranges).
  # tune: flocksim tune scenarios/baselines/compare/cheng2d.yaml --method olfati_saber --param
  #    olfati_saber.c1_gamma=0.5:20:log --param olfati_saber.c1_alpha=0.3:30:log --param
  #    olfati_saber.c1_beta=2:200:log --set olfati_saber.c1_gamma=5 --set olfati_saber.c1_alpha=3 --set
  #    olfati_saber.c1_beta=20 --budget 80 --runs 10 --holdout 20 --seed 1 (scripts/tune_worlds.sh)
  # tune: default objective: start 0.0428, best 0.762 (trial 73); held out (20 runs): start 0.0481, best 0.758
  olfati_saber: {olfati_saber.d: 1.0, olfati_saber.r: 1.2, olfati_saber.d_beta: 0.6, olfati_saber.r_beta: 0.72,
                 swarm.max_speed: 0.1, swarm.max_acceleration: 0.1, olfati_saber.c1_gamma: 0.554064,
                 olfati_saber.c1_alpha: 0.528025, olfati_saber.c1_beta: 3.05914}
  # tune: flocksim tune scenarios/baselines/compare/cheng2d.yaml --method reynolds --param
  #    reynolds.look_ahead=1:12:log --param reynolds.avoid_margin=0.05:0.5 --param reynolds.scale=0.2:1.2
  #    --param reynolds.w_sep=0.5:5 --set reynolds.look_ahead=2 --set reynolds.avoid_margin=0.2 --set
  #    reynolds.scale=0.4 --set reynolds.w_sep=1.5 --set swarm.ideal_sensor_range=2 --budget 80 --runs 10
  #    --holdout 20 --seed 1 (scripts/tune_worlds.sh)
  # tune: default objective: start 0.0961, best 0.586 (trial 17); held out (20 runs): start 0.065, best 0.45
  reynolds: {reynolds.migration: goal, reynolds.w_mig: 1.0, reynolds.scale: 0.580521,
             reynolds.avoid_margin: 0.29502, swarm.max_speed: 0.1, swarm.ideal_sensor_range: 2,
             swarm.max_acceleration: 0.1, reynolds.look_ahead: 4.61475, reynolds.w_sep: 2.23529}
  # tune: flocksim tune scenarios/baselines/compare/cheng2d.yaml --method vicsek --param vicsek.eta=0:3 --param
  #    swarm.comm_range=0.3:3 --set vicsek.eta=2 --set swarm.comm_range=1 --budget 80 --runs 10 --holdout 20
  #    --seed 1 (scripts/tune_worlds.sh)
  # tune: default objective: start 1.3e-05, best 0.0005 (trial 7); held out (20 runs): start 1.62e-05, best
  #    0.0005
  vicsek: {vicsek.eta: 0, swarm.comm_range: 1.97537}
  # tune: flocksim tune scenarios/baselines/compare/cheng2d.yaml --method vasarhelyi --param
  #    vasarhelyi.p_rep=0.01:2:log --param vasarhelyi.r0_rep=0.3:2 --param vasarhelyi.r0_shill=0.05:0.6 --param
  #    vasarhelyi.v_shill=0.02:2:log --set vasarhelyi.attraction=on --set vasarhelyi.p_rep=0.03 --set
  #    vasarhelyi.r0_rep=1 --set vasarhelyi.r0_shill=0.3 --set vasarhelyi.v_shill=2 --budget 80 --runs 10
  #    --holdout 20 --seed 1 (scripts/tune_worlds.sh)
  # tune: default objective: start 0.0381, best 0.729 (trial 75); held out (20 runs): start 0.038, best 0.719
  vasarhelyi: {vasarhelyi.propulsion: goal, vasarhelyi.v_flock: 0.1, swarm.max_speed: 0.12,
               vasarhelyi.r0_rep: 1.61071, vasarhelyi.r0_frict: 3.4, vasarhelyi.r0_shill: 0.6,
               vasarhelyi.max_acceleration: 0.2, vasarhelyi.attraction: on, vasarhelyi.p_rep: 0.0977507,
               vasarhelyi.v_shill: 0.258046}
  # tune: flocksim tune scenarios/baselines/compare/cheng2d.yaml --method argos_flocking --param
  #    argos_flocking.target_distance=0.3:1.5 --param argos_flocking.gain=0.02:0.5:log --set
  #    argos_flocking.target_distance=0.75 --set argos_flocking.gain=0.1 --budget 80 --runs 10 --holdout 20
  #    --seed 1 (scripts/tune_worlds.sh)
  # tune: default objective: start 0.00519, best 0.00598 (trial 69); held out (20 runs): start 0.00538, best
  #    0.00608
  argos_flocking: {argos_flocking.target_distance: 0.77688, argos_flocking.gain: 0.0870722}
