# Numerical soak for Method A (docs/robustness.md): 6 AmigoBots for 170,000
# periods (10^6 robot-steps). A converging current (drift = -0.03·p m/s,
# faster than v_max = 0.05 m/s beyond 1.7 m) pulls the flock onto a disc at
# the origin, pressing robots against it, against two polygons and into each
# other; contacts are resolved instead of ending the run. Sonar noise, message
# loss and a disabled robot are on. The soak checks that no state, log or
# summary holds a NaN or inf and that no robot ends up inside an obstacle.
name: soak-method-a
description: "stress: 6 AmigoBots, 170k periods, converging current onto obstacles, faults on"
controller: sa_flocking
seed: 7
time:
  dt: 0.5
  max_steps: 170000
world:
  contact: resolve
  obstacles:
    - circle: {center: [0, 0], radius: 0.6}
    - regular_polygon: {center: [1.2, 0.9], circumradius: 0.4, sides: 4, rotation_deg: 45}
    - regular_polygon: {center: [-1.0, -1.1], circumradius: 0.5, sides: 3, rotation_deg: 0}
swarm:
  count: 6
  kinematics: unicycle
  body_radius: 0.165
  process_noise_sigma: 0.01
  obstacle_sensor: sonar_ring
  deployment:
    positions: [[-3, 1], [-3, 0], [-3, -1], [3, 1], [3, 0], [3, -1]]
    heading_deg: 0
    initial_speed: 0.02
comms:
  loss_probability: 0.2
sa_flocking:
  desired_spacing: 1.0
  obstacle_range: 1.0
  proposal: symmetric
  speed_law: regulate
  share_period: 1.0
faults:
  disable:
    - {robot: 4, time: 5000}
  message_loss: {peer: 0.2}
  sensor_noise: {sonar_sigma: 0.05}
  drift:
    gradient: [-0.03, 0, 0, 0, -0.03, 0, 0, 0, 0]
