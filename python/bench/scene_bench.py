#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The overhead of the bindings: the paper's scene end to end through Python,
the same steps as bench/suite-bench's BM_SceneEndToEnd (read, check, recover,
centred placement). Run:
    PYTHONPATH=build/python python3 python/bench/scene_bench.py examples/table-setting.ara
    build/bench/suite-bench --benchmark_filter=SceneEndToEnd
"""

import sys
import time

import araplus


def end_to_end(text):
    p = araplus.read(text, "table-setting.ara")
    net = p.network()
    if net.add_all(p.constraints):
        raise SystemExit("the scene should be inconsistent")
    r = araplus.recommend_recovery(p)
    if r.outcome != "recovered":
        raise SystemExit("not recovered")
    return r.solution.boxes


def main(path):
    text = open(path).read()
    for _ in range(50):
        end_to_end(text)  # warm up
    # Wall and CPU time (the machine may be shared: CPU time is the fairer one).
    wall, cpu = float("inf"), float("inf")
    for _ in range(5):
        n = 500
        w, c = time.perf_counter(), time.process_time()
        for _ in range(n):
            end_to_end(text)
        wall = min(wall, (time.perf_counter() - w) / n)
        cpu = min(cpu, (time.process_time() - c) / n)
    print(f"python end to end: {wall * 1e6:.1f} us wall, {cpu * 1e6:.1f} us CPU per scene "
          "(best of 5 x 500)")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "examples/table-setting.ara")
