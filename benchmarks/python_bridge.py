#!/usr/bin/env python3
"""The cost of the Python bridge per robot-step (docs/python.md "What the
bridge costs"): the same scenario stepped with a trivial Python controller
(a constant velocity; then one that also reads its neighbours) and with the
engine's trivial C++ controller (the same constant velocity, method
"external" fed from C++). Prints µs per robot-step.

  PYTHONPATH=build/release/python python3 benchmarks/python_bridge.py [--robots 20] [--steps 2000]
"""

import argparse
import time

import numpy as np

import flocksim


class Constant(flocksim.Controller):
    def __init__(self, params, robot):
        super().__init__(params, robot)
        self.v = np.array([0.5, 0.0, 0.0])

    def decide(self, obs):
        return flocksim.Decision(velocity=self.v)


class Reads(Constant):
    def decide(self, obs):
        rel = obs.neighbour_positions
        return flocksim.Decision(velocity=self.v + 1e-3 * rel.sum(axis=0))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--robots", type=int, default=20)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    flocksim.register_method("bench_constant", Constant)
    flocksim.register_method("bench_reads", Reads)
    n, steps = args.robots, args.steps
    positions = [[3.0 * (i % 5), 3.0 * (i // 5), 0.0] for i in range(n)]
    base = {"name": "bridge", "time": {"dt": 0.1, "max_steps": steps},
            "swarm": {"count": n, "process_noise_sigma": 0.0, "deployment": {"positions": positions}}}

    def best(f):
        return min(f() for _ in range(args.repeat))

    def python_time(method):
        sc = flocksim.load(dict(base, controller=method))

        def once():
            sim = flocksim.Simulation(sc, seed=1)
            t0 = time.perf_counter()
            sim.step(steps)
            return time.perf_counter() - t0
        return best(once)

    cpp_sc = flocksim.load(dict(base, controller="external"))
    cpp = best(lambda: flocksim._flocksim._time_constant_velocity(cpp_sc, 1, steps, [0.5, 0.0, 0.0]))
    py_const = python_time("bench_constant")
    py_reads = python_time("bench_reads")
    rs = n * steps
    print(f"{n} robots x {steps} steps ({rs} robot-steps), best of {args.repeat}")
    print(f"C++ constant velocity (engine only)      {1e6 * cpp / rs:8.2f} us/robot-step")
    print(f"Python constant velocity                 {1e6 * py_const / rs:8.2f} us/robot-step"
          f"  (bridge {1e6 * (py_const - cpp) / rs:.2f})")
    print(f"Python reading neighbour_positions       {1e6 * py_reads / rs:8.2f} us/robot-step"
          f"  (bridge {1e6 * (py_reads - cpp) / rs:.2f})")


if __name__ == "__main__":
    main()
