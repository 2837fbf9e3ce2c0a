#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""`ara check` as a whole process on the scenes of issue 11, each against the
same binary on a two-object file (the process's own start-up, measured in the
same run), and optionally against a second `ara` (a baseline build):

    bench/check-scaling.py --ara build/ara --write-scene build/bench/write-scene \
        [--baseline OTHER/ara] [--rounds 5]

Rows: the random family of bench/generator.h at 1,000 to 100,000 objects (and
the growth exponent of check time against n, fitted on log-log), the family at
2,500 objects with one planted contradiction, and 1-D convex Allen networks of
800 intervals and 3,800 constraints (bench/allen-network.py), consistent and
with a planted contradiction. Times are the medians over the rounds of the
child's CPU time (user + system) and of its wall time; memory is the peak
resident set.
"""
import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def run(ara, path):
    start = time.perf_counter()
    proc = subprocess.Popen([ara, "check", path], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    return (os.waitstatus_to_exitcode(status), usage.ru_utime + usage.ru_stime, wall,
            usage.ru_maxrss / 1024)


def measure(ara, path, rounds):
    rows = [run(ara, path) for _ in range(rounds)]
    codes = {r[0] for r in rows}
    return (codes.pop() if len(codes) == 1 else None, statistics.median(r[1] for r in rows),
            statistics.median(r[2] for r in rows), max(r[3] for r in rows))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ara", required=True)
    ap.add_argument("--write-scene", required=True)
    ap.add_argument("--baseline")
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="check-scaling-")
    files = []
    tiny = os.path.join(tmp, "tiny.ara")
    with open(tiny, "w") as f:
        f.write("A <b, *> B\nA Size[1,2][1,2]\nB Size[1,2][1,2]\n")
    files.append(("start-up (2 objects)", tiny, None))
    for n in (1000, 3000, 10000, 30000, 100000):
        path = os.path.join(tmp, f"scene-{n}.ara")
        with open(path, "w") as f:
            subprocess.run([args.write_scene, str(n)], stdout=f, check=True)
        files.append((f"family n={n}", path, n))
    # One contradiction: o0 lies right of o10 by their Ats; the planted line says left.
    path = os.path.join(tmp, "scene-2500-x.ara")
    with open(path, "w") as f:
        subprocess.run([args.write_scene, "2500"], stdout=f, check=True)
        f.write("o0 <b, *> o10\n")
    files.append(("family n=2500, one contradiction", path, None))
    for flag, name in (([], "consistent"), (["--contradiction"], "inconsistent")):
        path = os.path.join(tmp, f"allen-800-{name}.ara")
        with open(path, "w") as f:
            subprocess.run([sys.executable, os.path.join(HERE, "allen-network.py"), "800"] + flag,
                           stdout=f, check=True)
        files.append((f"Allen 1-D n=800, 3800 constraints, {name}", path, None))
    binaries = [("ara", args.ara)] + ([("baseline", args.baseline)] if args.baseline else [])
    print("| scene | binary | exit | CPU ms | wall ms | peak MB |")
    print("| --- | --- | --- | --- | --- | --- |")
    fit = {}
    for label, path, n in files:
        for name, ara in binaries:
            code, cpu, wall, mem = measure(ara, path, args.rounds)
            print(f"| {label} | {name} | {code} | {cpu * 1e3:.1f} | {wall * 1e3:.1f} | {mem:.0f} |",
                  flush=True)
            if n is not None and name == "ara":
                fit[n] = cpu
    xs = [math.log(n) for n in sorted(fit)]
    ys = [math.log(fit[n]) for n in sorted(fit)]
    mx, my = statistics.mean(xs), statistics.mean(ys)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    print(f"\ngrowth exponent of CPU time against n, {min(fit)} to {max(fit)} objects: {slope:.2f}")


if __name__ == "__main__":
    main()
