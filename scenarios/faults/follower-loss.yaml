# Kim 2023 simulation 1 with two followers powering off mid-run (issue 5,
# docs/robustness.md). With the paper's roster the leader waits for them
# forever; the two improvements below let the swarm rebuild its tree and go
# on with everyone still reachable.
name: faults-follower-loss
description: "Kim 2023 sim 1 with followers 2 and 5 disabled at 60 s and 120 s"
controller: leader_flocking
seed: 1
time:
  dt: 1.0                 # s
  max_steps: 1500         # time limit, steps
world:
  obstacles:
    - sphere: {center: [75, 75, 75], radius: 25}
    - sphere: {center: [140, 130, 150], radius: 18}
    - sphere: {center: [60, 140, 90], radius: 20}
swarm:
  count: 10               # N (the leader is robot N-1)
  max_speed: 3.0          # S_i, m/s
  body_radius: 0.5        # m
  process_noise_sigma: 0.5  # σ of the position noise per step, m
  deployment:
    leader: [0, 0, 0]
    follower_half_width: 5.0   # followers uniform in [-F_R/2, F_R/2]^3
    max_redraws: 1000
comms:
  delay_steps: 0
  loss_probability: 0.0
mission:
  goal: [200, 200, 200]
  goal_tolerance: 3.0     # S_N·dt, m
leader_flocking:
  separation: {enabled: "off", leader_lockstep: "off"}  # as measured in docs/robustness.md (before issue 21's separation)
  scaled_timeouts: off       # the N-scaled timeouts these documented results were measured with
  roster_timeout_steps: 30   # improvement: forget followers silent this long while gathering
  parent_heartbeat: "on"     # improvement: a silent parent is a broken link
  follower_range: 10      # F_R, m
  leader_range: 20        # L_R, m
  eta: 1.0                # η of eq. (2)
  epsilon: 1.0            # ε of eq. (3); SM = L_R + ε
  sonar_range: 40         # leader sonar, m (> SM + S_N·dt = 24 m)
  meeting_distance: 3.0   # Algorithm 2 "met" radius, m (S·dt)
  circling_speed: 3.0     # m/s (S_N)
  gather_end_factor: 1.0  # paper: gathering ends as soon as eq. (2) holds
faults:
  disable:
    - {robot: 2, time: 60}
    - {robot: 5, time: 120}
