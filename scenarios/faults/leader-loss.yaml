# Kim 2023 simulation 2 with the leader powering off at 60 s (issue 5,
# docs/robustness.md). Kim admits the swarm cannot reach the goal without its
# leader; flocksim ends the run 120 s later with end_reason leader_lost and
# reports whether the followers stayed together and connected.
name: faults-leader-loss
description: "Kim 2023 sim 2 with the leader disabled at 60 s: followers hold together"
controller: leader_flocking
seed: 2
time:
  dt: 1.0                 # s
  max_steps: 1500         # time limit, steps
world:
  obstacles:
    - sphere: {center: [100, 100, 100], radius: 18}
    - sphere: {center: [150, 160, 145], radius: 10}
swarm:
  count: 5               # N (the leader is robot N-1)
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
  leader_silent: cohere      # followers keep their links once the leader falls silent
  leader_lost_steps: 0       # ... right after command_timeout_steps (docs/robustness.md's numbers)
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
    - {robot: leader, time: 60}
  leader_loss_grace: 120     # s the run goes on after the loss
