# expect: sa_flocking.proposal
controller: sa_flocking
swarm:
  count: 2
  deployment: {positions: [[0, 0], [0, 1]]}
sa_flocking:
  proposal: uniform
