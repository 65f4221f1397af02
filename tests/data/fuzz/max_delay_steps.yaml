# The largest delay_steps the loader accepts: step + 1 + delay overflowed int in
# Medium::send (UBSan), and the wrapped due step delivered every message at once.
swarm:
  count: 4
mission:
  goal: [200, 200, 200]
comms:
  delay_steps: 2147483647
