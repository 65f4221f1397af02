# The same world as vasarhelyi_cylinders.yaml run as SwarmLab's code does
# (BASELINES.md C.4): swarmlab_compat on (friction along v_i - v_j, every
# obstacle at any distance) and SwarmLab's dt = 0.01 s. SwarmLab's point mass
# (v <- v_cmd, q <- q + v dt) is the double integrator commanded
# a = (v_cmd - v)/dt, which this controller does; kinematics: holonomic
# gives the same trajectories.
name: vasarhelyi-swarmlab-compat
description: "Vasarhelyi 2018 as SwarmLab codes it: friction sign v_i - v_j, every obstacle at any range, dt = 0.01 s"
controller: vasarhelyi
seed: 1
time:
  dt: 0.01                # s
  max_steps: 7000          # 70 s
world:
  contact: end_run        # an obstacle contact fails the run
  obstacles:
    # SwarmLab's point-mass map (param_map.m): 300 m wide, 4 blocks per row,
    # 50 % streets, so cylinders 37.5 m wide (r = 18.75 m) on a 75 m grid,
    # staggered (create_shifted_buildings; ours: every other column shifted
    # by half a block), infinitely tall. SwarmLab's arena is off (is_active_arena).
    - cylinder: {center: [37.5, 37.5], radius: 18.75}
    - cylinder: {center: [37.5, 112.5], radius: 18.75}
    - cylinder: {center: [37.5, 187.5], radius: 18.75}
    - cylinder: {center: [37.5, 262.5], radius: 18.75}
    - cylinder: {center: [112.5, 75.0], radius: 18.75}
    - cylinder: {center: [112.5, 150.0], radius: 18.75}
    - cylinder: {center: [112.5, 225.0], radius: 18.75}
    - cylinder: {center: [112.5, 300.0], radius: 18.75}
    - cylinder: {center: [187.5, 37.5], radius: 18.75}
    - cylinder: {center: [187.5, 112.5], radius: 18.75}
    - cylinder: {center: [187.5, 187.5], radius: 18.75}
    - cylinder: {center: [187.5, 262.5], radius: 18.75}
    - cylinder: {center: [262.5, 75.0], radius: 18.75}
    - cylinder: {center: [262.5, 150.0], radius: 18.75}
    - cylinder: {center: [262.5, 225.0], radius: 18.75}
    - cylinder: {center: [262.5, 300.0], radius: 18.75}
swarm:
  count: 15
  kinematics: double_integrator   # a = (v_des - v)/dt: v <- v_des, q <- q + v dt (SwarmLab's point mass)
  max_speed: 7.0          # max_v, m/s
  body_radius: 0.5        # SwarmLab's r_coll, m: a contact is centres closer than 1 m
  process_noise_sigma: 0.0
  comm_range: 150         # SwarmLab's r: interaction radius, m
  deployment:
    # SwarmLab's start (param_swarm.m): uniform in a 20 m cube at
    # [-10, 150, 50] (NED z = -50: 50 m up), at rest.
    leader: [0, 160, 60]      # the centre of the cube (there is no leader)
    follower_half_width: 10
vasarhelyi:
  propulsion: migration
  u_ref: [1, 0]           # SwarmLab's u_ref = [1 0 0]
  v_flock: 6.0            # SwarmLab's v_ref, m/s
  swarmlab_compat: on
