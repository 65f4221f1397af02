# Numerical soak for Method B (docs/robustness.md): 20 robots for 50,000
# steps (10^6 robot-steps) under every fault at once. A converging current
# (drift = 0.2·x̂ − 0.1·p m/s, stronger than a robot beyond 30 m) pulls the swarm
# onto a sphere at the origin and presses robots against it and into each
# other; contacts are resolved instead of ending the run, so the soak checks
# that no state, log or summary ever holds a NaN or inf and that no robot
# ends up inside an obstacle. The goal sits beyond the sphere.
name: soak-method-b
description: "stress: 20 UUVs, 50k steps, converging current onto a sphere, every fault on"
controller: leader_flocking
seed: 7
time:
  dt: 1.0
  max_steps: 50000
world:
  contact: resolve
  obstacles:
    - sphere: {center: [0, 0, 0], radius: 15}
    - box: {min: [-60, -60, -70], max: [60, 60, -64]}
swarm:
  count: 20
  max_speed: 3.0
  body_radius: 0.5
  process_noise_sigma: 0.5
  deployment:
    leader: [-40, 0, 0]
    follower_half_width: 5.0
comms:
  loss_probability: 0.1
mission:
  goal: [150, 0, 0]
  stall_timeout: 0   # the soak is meant to stall: keep it running all 50,000 steps
leader_flocking:
  separation: {enabled: "off", leader_lockstep: "off"}  # as measured in docs/robustness.md (before issue 21's separation)
  scaled_timeouts: off       # the N-scaled timeouts these documented results were measured with
  follower_range: 10
  leader_range: 20
  sonar_range: 40
  roster_timeout_steps: 60
  parent_heartbeat: "on"
  leader_silent: cohere
  leader_lost_steps: 0       # cohere right after command_timeout_steps, as measured
faults:
  disable:
    - {robot: 3, time: 500}
    - {robot: 11, time: 20000}
  cuts:
    - {between: [0, 1], from: 100, until: 5000}
  message_loss: {leader: 0.2, peer: 0.3}
  message_delay_steps: {peer: 1}
  sensor_noise: {neighbour_sigma: 0.3, sonar_sigma: 0.5}
  drift:
    velocity: [0.2, 0, 0]
    gradient: [-0.1, 0, 0, 0, -0.1, 0, 0, 0, -0.1]
