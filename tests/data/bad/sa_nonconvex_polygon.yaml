# expect: world.obstacles[0].polygon.vertices
controller: sa_flocking
swarm:
  count: 2
  deployment: {positions: [[0, 0], [0, 1]]}
world:
  obstacles:
    - polygon: {vertices: [[5, 0], [7, 0], [6, 0.2], [7, 2], [5, 2]]}
