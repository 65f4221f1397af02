# Shared world (d) of `flocksim compare` (docs/comparison.md): a dense 2D field
# of mixed obstacles with a goal. Seventeen circles and regular polygons
# (triangles, squares, pentagons, hexagons) in staggered columns 1.5 m apart
# fill the strip 3 m <= x <= 12 m, |y| <= 3 m; three of them sit on the line
# to the goal, so every route weaves. It keeps the scale of cheng2d.yaml (five
# AmigoBots, 0.165 m bodies, the goal 14 m away, 600 s) so that the compare
# set's slowest method (sa_flocking behind its 0.03 m/s c-agent) can reach
# the goal within the horizon. Neighbouring obstacles leave gaps of
# 0.85-2.2 m between their surfaces (1.3 m typical): a five-robot flock at
# 1 m spacing must squeeze or split to pass. 2D: every
# method moves in the plane (compare writes swarm.planar for 3D methods).
name: compare-dense2d
description: "compare world (d): dense 2D field of 17 mixed obstacles, N=5, goal (14, 0), 600 s"
controller: sa_flocking
seed: 1
time:
  dt: 0.5                 # s (sa_flocking's control period; each method brings its own dt)
  max_steps: 1200         # the world's horizon: 600 s
world:
  obstacles:
    - circle: {center: [3.0, 1.8], radius: 0.4}
    - regular_polygon: {center: [3.0, -1.2], circumradius: 0.45, sides: 6, rotation_deg: 0}
    - regular_polygon: {center: [4.5, 3.0], circumradius: 0.45, sides: 3, rotation_deg: 90}
    - circle: {center: [4.5, 0.3], radius: 0.35}
    - regular_polygon: {center: [4.5, -2.7], circumradius: 0.45, sides: 4, rotation_deg: 45}
    - regular_polygon: {center: [6.0, 1.6], circumradius: 0.45, sides: 5, rotation_deg: 0}
    - circle: {center: [6.0, -1.0], radius: 0.4}
    - circle: {center: [7.5, 2.9], radius: 0.35}
    - regular_polygon: {center: [7.5, -0.2], circumradius: 0.45, sides: 4, rotation_deg: 0}
    - regular_polygon: {center: [7.5, -2.8], circumradius: 0.45, sides: 3, rotation_deg: -90}
    - regular_polygon: {center: [9.0, 1.5], circumradius: 0.45, sides: 6, rotation_deg: 30}
    - circle: {center: [9.0, -1.4], radius: 0.4}
    - regular_polygon: {center: [10.5, 2.8], circumradius: 0.45, sides: 4, rotation_deg: 45}
    - regular_polygon: {center: [10.5, 0.2], circumradius: 0.4, sides: 3, rotation_deg: 90}
    - circle: {center: [10.5, -2.6], radius: 0.35}
    - circle: {center: [12.0, 1.4], radius: 0.3}
    - regular_polygon: {center: [12.0, -1.3], circumradius: 0.4, sides: 5, rotation_deg: 36}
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
sa_flocking:
  desired_spacing: 1.0
  proposal: symmetric
  c_agent: {speed: 0.03, heading_deg: 0, start: [0, 0], gain: 1.0}
compare:
  # Cheng & Wang's flock has no goal of its own: the c-agent (docs/method-a.md §A.5) leads
  # it along +x to the goal, as in migration.yaml.
  sa_flocking: {sa_flocking.desired_spacing: 1.0, sa_flocking.proposal: symmetric,
                sa_flocking.c_agent: {speed: 0.03, heading_deg: 0, start: [0, 0], gain: 1.0}}
  # Kim's leader senses 40 m of sonar in a 3D sea; here the leader is the last
  # robot and its ranges are cut to the field's scale (as in cheng2d.yaml).
  # Its separation (docs/method-b.md §11) keeps 0.6 m between centres: two bodies and a margin.
  leader_flocking: {leader_flocking.follower_range: 3, leader_flocking.leader_range: 4,
                    leader_flocking.sonar_range: 10, leader_flocking.separation: {distance: 0.6}}
  # The baselines at the AmigoBots' scale (docs/comparison.md): spacing 1 m,
  # 0.1 m/s (twice Cheng & Wang's v_max), distances scaled by 1/7 (Olfati-Saber)
  # or 1/25 (Vásárhelyi's repulsion and friction ranges).
  olfati_saber: {olfati_saber.d: 1.0, olfati_saber.r: 1.2, olfati_saber.d_beta: 0.6, olfati_saber.r_beta: 0.72,
                 swarm.max_speed: 0.1, swarm.max_acceleration: 0.1}
  reynolds: {reynolds.migration: goal, reynolds.w_mig: 1.0, reynolds.scale: 0.4, reynolds.avoid_margin: 0.2, swarm.max_speed: 0.1, swarm.ideal_sensor_range: 1.0,
             swarm.max_acceleration: 0.1}
  vicsek: {}
  vasarhelyi: {vasarhelyi.propulsion: goal, vasarhelyi.v_flock: 0.1, swarm.max_speed: 0.12, vasarhelyi.r0_rep: 1.0,
               vasarhelyi.r0_frict: 3.4, vasarhelyi.r0_shill: 0.3, vasarhelyi.max_acceleration: 0.2}
