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


def main(svg_path=None):
    rules = knowledge()
    fork, table, knife, cup = (rules[n] for n in ("Fork", "Table", "Knife", "Cup"))

    # 1. Matching: the robot sees a fork, a knife and a table. Does it adhere?
    seen = [
        Observation("fork", [(31, 37), (11, 30)], fork),
        Observation("knife", [(40, 46), (10, 29)], knife),
        Observation("table2", [(0, 100), (0, 100)], table, fixed=True),
    ]
    matched = araplus.match(rules, seen)
    print("1. adheres:", matched.adheres)
    print("   observations in the conflict:", [seen[i].name for i in matched.conflicting_observations])

    # 2. Recovery. The same observations added to the network one statement at a
    # time: the knife's is refused, and the network stays as it was.
    net = rules.copy()
    refused = []
    for o in seen:
        obj = net.add_object(o.name)
        if o.fixed:
            net.set_fixed(obj)
        for c in (AtConstraint.box(obj, [(o_s, o_e) for o_s, o_e in zip(o_start(o), o_end(o))]),
                  BoxRelation(obj, net[o_knowledge_name(rules, o)], "eq", "eq")):
            result = net.add(c)
            if not result:
                print("   refused:", c, "conflicts with", len(result.conflicting), "constraints")
                refused.append(c)
    recovery = araplus.recommend_recovery(net, refused)
    print("2.", recovery)
    for names, rig in recovery.candidates:
        print(f"   remove {', '.join(names)}: rigidity {rig:.6f}")
    for move in recovery.moves:
        print(f"   move {move['object']} from {move['observed']} to {move['to']}")
    reference = araplus.recommend_recovery(net, refused, rigidity="reference", grid=1)
    print("   the authors' rigidity on an integer grid:",
          [f"{rig:.6f}" for _, rig in reference.candidates])

    # 3. Instantiation: with the knife picked up, where exactly to put the cup.
    place = rules.copy()
    for o in seen:
        if o.name == "knife":
            continue
        obj = place.add_object(o.name)
        assert place.add(AtConstraint.box(obj, [(o_s, o_e) for o_s, o_e in zip(o_start(o), o_end(o))]))
        assert place.add(BoxRelation(obj, place[o_knowledge_name(rules, o)], "eq", "eq"))
    cup_place = araplus.instantiate(place, place["Cup"])
    print("3. put the cup at", cup_place.centered)
    print("   admissible:", cup_place.region)
    x_start = place.range("Cup", "x", "start")
    print(f"   Cup.x- in [{x_start.lo}, {x_start.hi}]")

    # 4. The picture of the recovery.
    problem = araplus.problem_of(net, refused)
    svg = araplus.render(problem, recover=True, file="table setting")
    if svg_path:
        with open(svg_path, "w") as f:
            f.write(svg)
        print("4. wrote", svg_path)
    return recovery, cup_place


def o_start(o):
    return o.box.start


def o_end(o):
    return o.box.end


def o_knowledge_name(rules, o):
    return rules.name(o.knowledge)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
