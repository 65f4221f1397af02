# expect: world.obstacles[1].sphere.radius
world:
  obstacles:
    - box: {min: [50, 50, 50], max: [60, 60, 60]}
    - sphere: {center: [100, 100, 100], radius: -2}
swarm:
  count: 4
mission:
  goal: [200, 200, 200]
