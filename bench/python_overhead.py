#!/usr/bin/env python3
"""What a Python user pays per call of the lt3b module, against the C++ figures of
indirect_bench (bench/README.md): one right-hand side, and one propagation of the 10 N extremal.

    PYTHONPATH=build/python python3 bench/python_overhead.py
"""

import pathlib
import time
import timeit

import numpy as np

import lt3b

ROOT = pathlib.Path(__file__).resolve().parents[1]


def best_us(statement, number):
    """Best of 5 repeats, CPU microseconds per call: on a shared machine the CPU time of this
    process, as Google Benchmark's CPU column, is what compares with the C++ figures."""
    timer = timeit.Timer(statement, timer=time.process_time)
    return min(timer.repeat(number=number, repeat=5)) / number * 1e6


def main():
    case = lt3b.Case("10N")
    # The extremal without the bound, as indirect_bench's: propagate() applies no touch's jump.
    path = ROOT / "docs" / "10N" / "indirect_unconstrained.json"
    extremal = lt3b.IndirectResult.from_json(case, path.read_text(), str(path))
    system = lt3b.MinTimeSystem(case)
    cr3bp = lt3b.Cr3bpSystem(case)
    y0 = np.concatenate([case.initial, [1.0], extremal.lambda0])
    x0 = y0[:7].copy()
    tf = extremal.tf
    alpha = np.array([0.0, 1.0, 0.0])

    rhs = best_us(lambda: system.rhs(y0), 20000)
    jac = best_us(lambda: system.jacobian(y0), 5000)
    rhs7 = best_us(lambda: cr3bp.rhs(x0, alpha, 1.0), 20000)
    noop = best_us(lambda: None, 20000)
    full = lt3b.propagate(system, y0, tf)
    steps = full.steps
    prop_all = best_us(lambda: lt3b.propagate(system, y0, tf), 50)
    prop_end = best_us(lambda: lt3b.propagate(system, y0, tf, t_eval=[tf]), 50)
    print(f"10 N extremal: tf {tf:.6f} TU, {steps} accepted steps, {full.rejected_steps} rejected")
    print(f"python lambda call alone          {noop:8.3f} us")
    print(f"MinTimeSystem.rhs (14)            {rhs:8.3f} us per call")
    print(f"MinTimeSystem.jacobian (14 x 14)  {jac:8.3f} us per call")
    print(f"Cr3bpSystem.rhs (7)               {rhs7:8.3f} us per call")
    print(f"propagate, every step returned    {prop_all:8.1f} us ({prop_all / steps:.3f} us/step)")
    print(f"propagate, end point only         {prop_end:8.1f} us ({prop_end / steps:.3f} us/step)")


if __name__ == "__main__":
    main()
