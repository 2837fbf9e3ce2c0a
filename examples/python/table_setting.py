#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The paper's table-setting scene (Mansouri and Pecora 2013, Section VII),
built in code step by step: knowledge, matching, recovery, instantiation and a
picture. The same scene as examples/table-setting.ara; docs/python.md walks
through it. Run with PYTHONPATH=build/python (see the README)."""

import sys

import araplus
from araplus import AtConstraint, AxisRelation, BoxRelation, Network, Observation, SizeConstraint


def knowledge() -> Network:
    """General knowledge of a well-set table (the rules)."""
    net = Network(dimensions=2)
    fork, table, knife, cup = (net.add_object(n) for n in ("Fork", "Table", "Knife", "Cup"))
    # 5 from every edge of the table, at most 20 from the robot's edge.
    on_table = (AxisRelation("d", "[5,inf)", "[5,inf)"), AxisRelation("d", "[5,20]", "[5,inf)"))
    for thing in (fork, knife, cup):
        assert net.add(BoxRelation(thing, table, *on_table))
    assert net.add(BoxRelation(fork, cup, AxisRelation("b", "[10,15]"), "di"))  # forks left of cups
    assert net.add(BoxRelation(knife, cup, AxisRelation("bi", "[10,15]"), "di"))  # knives right
    assert net.add(SizeConstraint(fork, "[4,8]", "[18,24]"))
    assert net.add(SizeConstraint(knife, (4, 8), (18, 24)))  # a pair is a closed range too
    assert net.add(SizeConstraint(cup, "[4,7]", "[4,7]"))
    return net


# What the robot sees, in the table's frame: name, box ((x-, x+), (y-, y+)), the
# knowledge object it is, and whether it is immovable.
SEEN = [
    ("fork", [(31, 37), (11, 30)], "Fork", False),
    ("knife", [(40, 46), (10, 29)], "Knife", False),
    ("table2", [(0, 100), (0, 100)], "Table", True),
]


def observe(net: Network, seen):
    """Adds each observation to `net` one statement at a time (an exact `At` and
    `<eq, eq>` with its knowledge object); returns the constraints refused."""
    refused = []
    for name, box, known, fixed in seen:
        obj = net.add_object(name)
        net.set_fixed(obj, fixed)
        for c in (AtConstraint.box(obj, box), BoxRelation(obj, net[known], "eq", "eq")):
            result = net.add(c)
            if not result:  # refused: the network is exactly as it was
                print(f"   refused {name}: it conflicts with {len(result.conflicting)} constraints")
                refused.append(c)
    return refused


def main(svg_path=None):
    rules = knowledge()

    # 1. Matching: does the observed table adhere to the knowledge?
    matched = araplus.match(
        rules, [Observation(n, box, rules[k], fixed) for n, box, k, fixed in SEEN]
    )
    print("1. adheres:", matched.adheres)
    print("   observations in the conflict:",
          [SEEN[i][0] for i in matched.conflicting_observations])

    # 2. Recovery: which observed object to move, and where.
    net = rules.copy()
    refused = observe(net, SEEN)
    recovery = araplus.recommend_recovery(net, refused)
    print("2.", recovery)
    for names, rig in recovery.candidates:
        print(f"   remove {', '.join(names)}: rigidity {rig:.6f}")
    for move in recovery.moves:
        print(f"   move {move['object']} from {move['observed']} to {move['to']}")
    reference = araplus.recommend_recovery(net, refused, rigidity="reference", grid=1)
    print("   the authors' rigidity on an integer grid:",
          ", ".join(f"{rig:.6f}" for _, rig in reference.candidates))

    # 3. Instantiation: with the knife picked up, where exactly to put the cup.
    place = rules.copy()
    assert not observe(place, [s for s in SEEN if s[0] != "knife"])
    cup = araplus.instantiate(place, "Cup")
    print("3. put the cup at", cup.centered)
    print("   admissible:", cup.region)
    x = place.range("Cup", "x", "start")
    print(f"   Cup.x- in {x} (lo {x.lo!r}, hi {x.hi!r})")

    # 4. The picture of the recovery, drawn as `ara render --recover` draws it.
    svg = araplus.render(net, more=refused, recover=True, file="table setting")
    if svg_path:
        with open(svg_path, "w") as f:
            f.write(svg)
        print("4. wrote", svg_path)
    return recovery, cup


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
