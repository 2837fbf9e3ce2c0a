# SPDX-License-Identifier: MIT
# The library through Python: values in user units and exact values out, the
# paper's scene built in code (matching, the transactional add, recovery on a
# network, instantiation, describe, rigidity, pictures), and bad values that
# raise the documented errors and never crash the interpreter.
import decimal
import math
import random
import runpy
from fractions import Fraction

import pytest

import araplus
from araplus import AtConstraint, AxisRelation, BoxRelation, Network, Range, SizeConstraint


def test_values_in_every_form_are_exact():
    assert araplus.exact(5) == 5
    assert araplus.exact(2.5) == Fraction(5, 2)
    assert araplus.exact("0.1") == Fraction(1, 10)
    assert araplus.exact(0.1) == Fraction(1, 10)  # the nearest millionth
    assert araplus.exact(Fraction(1, 4)) == Fraction(1, 4)
    assert araplus.exact(decimal.Decimal("0.000001")) == Fraction(1, 1000000)
    assert type(araplus.exact(3)) is Fraction


def test_range_is_a_value_type():
    r = Range(5, 20)
    assert (r.lo, r.hi, r.lo_open, r.hi_open) == (5, 20, False, False)
    assert r == Range.parse("[5,20]") and hash(r) == hash(Range.parse("[5,20]"))
    assert repr(r) == "Range('[5,20]')" and str(r) == "[5,20]"
    p = Range.positive()
    assert (p.lo, p.hi, p.lo_open, p.hi_open) == (0, math.inf, True, True)
    assert Range.parse("[-inf,3)").lo == -math.inf and Range.parse("[-inf,3)").hi_open
    assert 7 in r and 4 not in r and Fraction(41, 2) not in r
    assert Range(lo="0.5", hi=Fraction(3, 4), hi_open=True) == Range.parse("[0.5,0.75)")


def test_bad_values_raise_the_documented_errors():
    with pytest.raises(araplus.RangeError):
        araplus.exact(math.nan)
    with pytest.raises(araplus.RangeError):
        araplus.exact(math.inf)
    with pytest.raises(araplus.RangeError):
        araplus.exact(Fraction(1, 3))
    with pytest.raises(araplus.RangeError):
        araplus.exact(10**30)
    with pytest.raises(araplus.RangeError):
        araplus.exact("0.0000001")
    with pytest.raises(TypeError):
        araplus.exact(True)
    with pytest.raises(TypeError):
        araplus.exact([1])
    with pytest.raises(araplus.InvalidConstraint, match="empty range"):
        Range(20, 5)
    with pytest.raises(araplus.InvalidConstraint, match="empty range"):
        Range.parse("(5,5)")
    with pytest.raises(araplus.RangeError):
        SizeConstraint(Network().add_object("A"), (1, math.nan))
    assert issubclass(araplus.ParseError, araplus.Error)
    assert issubclass(araplus.RangeError, araplus.Error)


def test_an_object_of_another_network_is_refused_and_nothing_changes():
    a, b = Network(), Network()
    x = a.add_object("X")
    b.add_object("Y")
    before = len(b.constraints())
    with pytest.raises(araplus.InvalidConstraint):
        b.add(SizeConstraint(x, (1, 2), (1, 2)))
    with pytest.raises(araplus.InvalidConstraint):
        b.range(x, "x", "start")
    with pytest.raises(araplus.InvalidConstraint):
        araplus.region(b, x)
    with pytest.raises(araplus.InvalidConstraint):
        araplus.instantiate(b, x)
    p = araplus.Problem()
    with pytest.raises(araplus.InvalidConstraint):
        p.add(SizeConstraint(x, (1, 2)))
    assert len(b.constraints()) == before and len(p.constraints) == 0


def knowledge():
    ns = runpy.run_path(str(__import__("pathlib").Path(__import__("os").environ["ARAPLUS_SOURCE"])
                            / "examples/python/table_setting.py"))
    return ns


def test_the_papers_scene_in_code(tmp_path):
    ns = knowledge()
    recovery, cup = ns["main"](str(tmp_path / "scene.svg"))
    assert recovery.outcome == "recovered" and recovery.culprits == ["knife"]
    assert [names for names, _ in recovery.candidates] == [["fork"], ["knife"]]
    assert recovery.moves[0]["object"] == "knife"
    assert (tmp_path / "scene.svg").read_text().startswith("<?xml") or \
        "<svg" in (tmp_path / "scene.svg").read_text()
    # The cup goes where `ara solve examples/place-cup.ara` puts it.
    box = cup.centered
    assert all(type(v) is Fraction for v in box.start + box.end)
    assert box.end[0] - box.start[0] in Range(4, 7)


def test_the_transactional_add_names_the_conflict_with_source_lines(source):
    p = araplus.read_file(str(source / "examples/table-setting.ara"))
    net = p.network()
    result = net.add_all(p.constraints)
    assert not result and len(net.constraints()) == 0
    lines = sorted(c.constraint.source.line for c in result.conflicting)
    assert lines and all(c.constraint.source.file.endswith("table-setting.ara")
                         for c in result.conflicting)
    check = araplus.check(p)
    assert not check and sorted(c.source.line for c in check.conflict) == lines
    # The same conflict, one constraint at a time: the first refused leaves the network as it was.
    net = p.network()
    refused = [c for c in p.constraints if not net.add(c)]
    assert refused
    r = araplus.recommend_recovery(net, refused)
    assert r.culprits == ["knife"]
    r2 = araplus.recover(net, refused, rigidity="reference", grid=1)
    assert r2.culprits == ["knife"]
    assert [round(rig, 6) for _, rig in r2.candidates] == [0.272078, 0.271767]


def test_solutions_iterate_over_objects_and_give_exact_boxes(source):
    p = araplus.read_file(str(source / "examples/place-cup.ara"))
    s = araplus.solve(p)
    assert list(s) == p.names and len(s) == len(p.names)
    assert s["fork"].start == (31, 11) and s["fork"].end == (37, 30)
    assert "Cup" in s.regions and "fork" not in s.regions
    lower = araplus.solve(p, "lower")
    assert lower["Cup"].start[0] >= s.regions["Cup"].lower[0].lo
    net = p.network()
    assert net.add_all(p.constraints)
    assert araplus.solve(net)["fork"] == s["fork"]
    assert [str(r) for r in araplus.describe(net)] == [str(r) for r in araplus.describe(p)]
    assert 0 < araplus.rigidity(net) <= 1 and 0 < araplus.rigidity(net, "reference") <= 1
    place = araplus.instantiate(net, "Cup")
    assert len(place.windows) == 2 and place.exact
    assert araplus.window(net, "Cup", "x").polygon()


def test_relations_as_in_the_format():
    assert str(araplus.Relation("{b,m,o}")) == "{b,m,o}"
    assert araplus.Relation("*").is_convex() and not araplus.Relation("{b,o}").is_convex()
    assert araplus.Relation("before") == araplus.Relation(araplus.Atom.b)
    assert araplus.Atom.b.inverse == araplus.Atom.bi
    with pytest.raises(araplus.InvalidConstraint):
        araplus.Relation("x")
    with pytest.raises(araplus.InvalidConstraint):
        AxisRelation("{b,m}", (1, 2))
    with pytest.raises(araplus.InvalidConstraint):
        AxisRelation("m", (1, 2))
    net = Network(1)
    a, b = net.add_object("A"), net.add_object("B")
    with pytest.raises(araplus.InvalidConstraint):
        net.add(BoxRelation(a, b, "{b,o}"))  # not convex
    with pytest.raises(araplus.InvalidConstraint):
        net.add(BoxRelation(a, b, "b", "b"))  # a y relation in 1-D
    assert net.add(BoxRelation(a, b, AxisRelation("b", "[2,3]")))
    assert net.range(b, 0, "start").lo == 2 or net.range(b, 0, "start").lo == -math.inf


def test_parse_errors_carry_every_diagnostic():
    with pytest.raises(araplus.ParseError) as e:
        araplus.read("A <x, b> B\nA <b[15,10], b> B\n", "t.ara")
    ds = e.value.diagnostics
    assert [(d.file, d.line) for d in ds] == [("t.ara", 1), ("t.ara", 2)]
    assert ds[1].message == "lower bound 15 is above upper bound 10"
    with pytest.raises(araplus.ParseError):
        araplus.read("Cup <b, b> cup\ncup <b, b> Cup\n", strict=True)
    assert araplus.read("Cup <b, b> cup\ncup <b, b> Cup\n").warnings
    with pytest.raises(araplus.Error):
        araplus.read_file("/nonexistent/file.ara")


BAD = [math.nan, math.inf, -math.inf, 1e300, 10**40, -(10**40), "nan", "1e400", "abc", "",
       "0.0000001", Fraction(1, 3), None, True, [], {}, (1,), (1, 2, 3), object(), "[5,3]",
       "(1,1)", (5, 3), (math.nan, 1), (1, math.inf), "[1,2", -1, 0, 3, 2.5, "(0,inf)"]


def test_random_bad_values_raise_and_never_crash():
    rng = random.Random(12)
    other = Network().add_object("Other")
    ok_errors = (araplus.Error, TypeError, ValueError, KeyError, IndexError, OverflowError)
    raised = 0
    for _ in range(3000):
        net = Network(rng.choice([1, 2, 3]))
        a, b = net.add_object("A"), net.add_object("B")
        v = lambda: rng.choice(BAD)  # noqa: E731
        obj = lambda: rng.choice([a, b, other, "A", "nope", 7, None])  # noqa: E731
        calls = [
            lambda: Range(v(), v(), rng.random() < 0.5, rng.random() < 0.5),
            lambda: net.add(SizeConstraint(obj(), v(), v())),
            lambda: net.add(AtConstraint(obj(), [v(), v()], [v(), v()])),
            lambda: net.add(AtConstraint.box(obj(), [(v(), v()), (v(), v())])),
            lambda: net.add(BoxRelation(obj(), obj(), AxisRelation(rng.choice(["b", "d", "o"]),
                                                                   v()), v())),
            lambda: net.range(obj(), v(), v()),
            lambda: net.length(obj(), v()),
            lambda: araplus.Network(v(), v()),
            lambda: araplus.solve(net, v()),
            lambda: araplus.region(net, obj()),
            lambda: araplus.window(net, obj(), v()),
            lambda: araplus.instantiate(net, obj()),
            lambda: araplus.match(net, [araplus.Observation("o", [(v(), v())] * net.dimensions,
                                                            obj())]),
            lambda: araplus.recommend_recovery(net, [], rigidity=v(), grid=v()),
            lambda: araplus.recover(net, rigidity=rng.choice(["pairwise", "x"]), grid=v()),
            lambda: net.set_fixed(obj(), True),
            lambda: araplus.Problem(v()),
            lambda: araplus.render(net, solve=True, recover=True),
        ]
        before = len(net.constraints())
        try:
            rng.choice(calls)()
        except ok_errors:
            raised += 1
            assert len(net.constraints()) == before
    assert raised > 1000


def test_independent_culprit_groups_and_search_limits():
    # Three pairs each too close for its rule: 2^3 culprit sets, three groups.
    lines = ["dimensions 1"]
    for i in range(3):
        lines += [f"P{i} <b[5,inf)> Q{i}", f"P{i} At[{100 * i},{100 * i}][{100 * i + 1},{100 * i + 1}]",
                  f"Q{i} At[{100 * i + 2},{100 * i + 2}][{100 * i + 3},{100 * i + 3}]"]
    p = araplus.read("\n".join(lines) + "\n", "pairs.ara")
    c = araplus.find_culprits(p)
    assert (c.candidate_count, len(c.candidates), len(c.groups)) == (8, 8, 3)
    assert [[p.names[o.index] for o in g.objects] for g in c.groups] == [["P0", "Q0"], ["P1", "Q1"], ["P2", "Q2"]]
    product = araplus.find_culprits(p, max_candidates=4)
    assert (product.candidate_count, product.candidates) == (8, [])
    assert len(product.culprits) == 3
    with pytest.raises(araplus.SearchLimitError, match="more than 1 culprit sets"):
        araplus.find_culprits(p, max_candidates=1)
    assert issubclass(araplus.SearchLimitError, araplus.Error)
    with pytest.raises(araplus.InvalidConstraint):
        araplus.find_culprits(p, timeout=-1)
