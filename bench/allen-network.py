#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Writes a random convex Allen network in the style of the qualitative solvers'
benchmarks (GQR's kind), as a 1-D `.ara` file:

    bench/allen-network.py N [--degree D] [--seed S] [--contradiction] > net.ara

N intervals get a hidden scenario (random integer endpoints); D N / 2 random
pairs (D = 9.5: 4.75 N constraints) each get a random convex relation that
contains the pair's true atom, so the network is consistent. With
--contradiction, three intervals X, Y, Z that lie apart in that order get
`X <b> Y`, `Y <b> Z` and `Z <{b,m}> X` as well: a planted cycle that makes the
network inconsistent, explained by those three.
"""
import argparse
import random

# An atom is the pair of places of A- and A+ among B- and B+ (0 before, 1 at B-,
# 2 inside, 3 at B+, 4 after); a convex relation is the atoms of a box of places.
ATOMS = {(0, 0): "b", (0, 1): "m", (0, 2): "o", (0, 3): "fi", (0, 4): "di", (1, 2): "s",
         (1, 3): "eq", (1, 4): "si", (2, 2): "d", (2, 3): "f", (2, 4): "oi", (3, 4): "mi",
         (4, 4): "bi"}


def place(x, lo, hi):
    return 0 if x < lo else 1 if x == lo else 2 if x < hi else 3 if x == hi else 4


def atom(a, b):
    return (place(a[0], b[0], b[1]), place(a[1], b[0], b[1]))


def convex_around(rng, true):
    s, e = true
    lo_s, hi_s = rng.randint(0, s), rng.randint(s, 4)
    lo_e, hi_e = rng.randint(0, e), rng.randint(e, 4)
    names = [n for (x, y), n in ATOMS.items() if lo_s <= x <= hi_s and lo_e <= y <= hi_e]
    return names[0] if len(names) == 1 else "{" + ",".join(names) + "}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("n", type=int)
    ap.add_argument("--degree", type=float, default=9.5)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--contradiction", action="store_true")
    args = ap.parse_args()
    rng = random.Random(args.seed)
    n = args.n
    span = 4 * n
    iv = []
    for _ in range(n):
        a = rng.randint(0, span)
        iv.append((a, a + rng.randint(1, max(2, span // 20))))
    out = ["dimensions 1", "objects " + ", ".join(f"I{i}" for i in range(n))]
    pairs = set()
    while len(pairs) < int(args.degree * n / 2):
        i, j = rng.randrange(n), rng.randrange(n)
        if i != j and (j, i) not in pairs:
            pairs.add((i, j))
    for i, j in sorted(pairs):
        out.append(f"I{i} <{convex_around(rng, atom(iv[i], iv[j]))}> I{j}")
    if args.contradiction:
        while True:
            x, y, z = sorted(rng.sample(range(n), 3), key=lambda k: iv[k][0])
            if iv[x][1] < iv[y][0] and iv[y][1] < iv[z][0]:
                break
        out += [f"I{x} <b> I{y}", f"I{y} <b> I{z}", f"I{z} <{{b,m}}> I{x}"]
    print("\n".join(out))


if __name__ == "__main__":
    main()
