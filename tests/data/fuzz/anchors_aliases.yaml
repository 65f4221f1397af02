# Aliases: a list that contains itself, and a "billion laughs" chain that would
# hold 9^4 items if expanded; the loader looks only one level into each.
lol1: &lol1 [x, x, x, x, x, x, x, x, x]
world:
  obstacles: &self [*self]
swarm:
  count: 4
  deployment:
    positions: &lol2 [*lol1, *lol1, *lol1, *lol1]
mission:
  goal: &lol3 [*lol2, *lol2, *lol2]
