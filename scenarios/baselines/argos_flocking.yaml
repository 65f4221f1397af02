name: argos-flocking-100
description: ARGoS's foot-bot flocking example (docs/baseline-models.md §C.5) with 100 foot-bots at 10 robots/m² in [0, L]², L = √10 m, the light at (L + 3.9, −1.3, 0.5) m
controller: argos_flocking
time: {dt: 0.1, max_steps: 600}
world:
  robot_collisions: resolve  # the physics: solid discs
  light: [7.062277660168379, -1.3, 0.5]
swarm:
  count: 100
  occlusion: none  # ARGoS's camera rays pass above the bodies
  body_radius: 0.085036758  # the foot-bot's
  body_height: 0.146899733
  light_sensor: {range: 7.5, occlusion: robots}
  deployment:
    square_side: 3.1622776601683795
    square_center: [1.5811388300841898, 1.5811388300841898]
    random_headings: true
    no_overlap: true
