# SPDX-License-Identifier: MIT
# The library through Python: values in user units and exact values out, the
# paper's scene built in code (matching, the transactional add, recovery on a
# network, instantiation, describe, rigidity, pictures), disjunctions built in
# code and decided by search (scenarios, hulls and conflicts worked out by hand),
# and bad values that raise the documented errors and never crash the interpreter.
import decimal
import math
import random
import runpy
import subprocess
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


def test_a_frame_of_observations_is_added_and_taken_back_out(source):
    p = araplus.read_file(str(source / "examples/table-setting.ara"))
    net = p.network()

    def observes(c, name):
        return isinstance(c.what, AtConstraint) and net.name(c.what.object) == name

    assert net.add_all([c for c in p.constraints if not observes(c, "fork")])
    knife = next(e.id for e in net.constraints() if observes(e.constraint, "knife"))
    net.remove(knife)
    ranges = lambda: [net.range(o, a, s) for o in net for a in "xy" for s in ("start", "end")]
    before, kept = ranges(), len(net.constraints())
    frame = net.add_all([c for c in p.constraints if observes(c, "fork")])
    assert frame and len(net.constraints()) == kept + 1
    assert net.range("Fork", "x", "start") == Range(31, 31)
    with pytest.raises(araplus.InvalidConstraint,
                       match=f"no constraint {knife.value} in the network"):
        net.remove_all(frame.ids + [knife])
    assert len(net.constraints()) == kept + 1
    with pytest.raises(TypeError):
        net.remove_all([1, 2])
    net.remove_all(frame.ids)
    assert len(net.constraints()) == kept and ranges() == before


def test_large_axes_are_solved_on_their_edges(write_scene):
    scene = subprocess.run([write_scene, "600", "1"], capture_output=True, text=True, check=True)
    p = araplus.read(scene.stdout)
    net = p.network()
    assert net.add_all(p.constraints)
    assert araplus.solves_on_edges(net, "x") and araplus.solves_on_edges(net, 1)
    s = araplus.solve(net)
    assert araplus.solves_on_edges(net, 0)  # no matrix was built
    closed = p.network()
    closed.add_all(p.constraints)
    araplus.rigidity(closed)  # builds the matrices
    assert not araplus.solves_on_edges(closed, 0)
    t = araplus.solve(closed)
    assert [s[n] for n in p.names] == [t[n] for n in p.names]
    with pytest.raises(araplus.InvalidConstraint, match="no axis 2"):
        araplus.solves_on_edges(net, 2)


def test_recovery_takes_the_callers_check(source):
    p = araplus.read_file(str(source / "examples/table-setting.ara"))
    checked = p.network().add_all(p.constraints)
    assert not checked
    r, alone = araplus.recommend_recovery(p, checked), araplus.recommend_recovery(p)
    assert r.culprits == alone.culprits == ["knife"]
    assert r.candidates == alone.candidates
    assert r.moves[0]["to"] == alone.moves[0]["to"]
    on_grid = araplus.recommend_recovery(p, p.network(1).add_all(p.constraints), "reference", 1)
    assert [round(rig, 6) for _, rig in on_grid.candidates] == [0.272078, 0.271767]
    # A check of another problem, or of a problem with disjunctions, is refused.
    other = araplus.read_file(str(source / "examples/place-cup.ara"))
    with pytest.raises(araplus.InvalidConstraint, match="the check given is of another problem"):
        araplus.recommend_recovery(other, checked)
    apart = araplus.read_file(str(source / "examples/cups-apart.ara"))
    with pytest.raises(araplus.InvalidConstraint, match="recovered on its own scenario"):
        araplus.recommend_recovery(apart, apart.network().add_all(apart.constraints))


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


# --- Disjunctions (search.h) ---------------------------------------------------

def shelf_with_apart(a_size=3):
    """1-D: a shelf [0,12], B observed at [4,6], A of `a_size` on the shelf and at
    least 1 apart from B: A = [0,3] before B, or A- in [7, 12 - a_size] after it."""
    p = araplus.Problem(1)
    shelf, a, b = (p.object(n) for n in ("Shelf", "A", "B"))
    p.set_fixed(shelf)
    p.add(AtConstraint.box(shelf, [(0, 12)]))
    p.add(SizeConstraint(a, a_size))
    p.add(AtConstraint.box(b, [(4, 6)]))
    p.add(BoxRelation(a, shelf, AxisRelation("d", "[0,inf)", "[0,inf)")))
    p.add(araplus.Disjunction(a, b, [[AxisRelation("b", "[1,inf)")],
                                     [AxisRelation("bi", "[1,inf)")]]))
    return p


def test_disjunctions_in_code_are_the_formats():
    p = shelf_with_apart()
    assert len(p.constraints) == 4 and len(p.disjunctions) == 1
    assert repr(p) == "Problem(1-D, 3 objects, 4 constraints, 1 disjunctions)"
    d = p.disjunctions[0]
    assert (p.name(d.a), p.name(d.b), len(d), d.source) == ("A", "B", 2, None)
    assert [str(x[0]) for x in d.disjuncts] == ["b[1,inf)", "bi[1,inf)"]
    assert [str(x[1]) for x in d.disjuncts] == ["*", "*"]
    assert str(d.choose(1).what.axes[0]) == "bi[1,inf)"
    with pytest.raises(IndexError):
        d.choose(2)
    # `A apart[1] B` reads as the same two disjuncts, with its source.
    text = araplus.read("dimensions 1\nA apart[1] B\n", "t.ara")
    read = text.disjunctions[0]
    assert [str(x[0]) for x in read.disjuncts] == ["b[1,inf)", "bi[1,inf)"]
    assert (read.source.line, read.source.text) == (2, "A apart[1] B")
    # A box relation with a set that is not convex is a disjunction, as in the format.
    q = araplus.Problem(2)
    a, b = q.object("A"), q.object("B")
    q.add(BoxRelation(a, b, "{b,m,bi}", "{b,bi}"))
    assert q.constraints == [] and len(q.disjunctions) == 1
    assert [(str(x[0]), str(x[1])) for x in q.disjunctions[0].disjuncts] == \
        [("{b,m}", "b"), ("{b,m}", "bi"), ("bi", "b"), ("bi", "bi")]
    same = araplus.read("A <{b,m,bi}, {b,bi}> B\n").disjunctions[0]
    assert [tuple(map(str, x)) for x in same.disjuncts] == \
        [tuple(map(str, x)) for x in q.disjunctions[0].disjuncts]
    assert [str(r) for r in araplus.Relation("{b,m,bi}").convex_cover()] == ["{b,m}", "bi"]
    assert araplus.Relation("{o,s,d}").convex_cover() == [araplus.Relation("{o,s,d}")]
    assert araplus.Relation.none().convex_cover() == []
    # Written back: all or nothing, objects checked.
    q.disjunctions = []
    assert len(q.disjunctions) == 0
    with pytest.raises(araplus.InvalidConstraint):
        q.disjunctions = [araplus.Disjunction(Network().add_object("X"), b, [["b"]])]
    with pytest.raises(TypeError):
        q.disjunctions = [BoxRelation(a, b, "b")]
    with pytest.raises(araplus.InvalidConstraint):
        q.extend([araplus.Disjunction(a, b, [["b"]]), SizeConstraint(Network().add_object("X"), 1)])
    assert len(q.disjunctions) == 0 and q.constraints == []
    with pytest.raises(araplus.InvalidConstraint, match="convex on every axis"):
        araplus.Disjunction(a, b, [["{b,bi}"]])
    with pytest.raises(araplus.InvalidConstraint):
        araplus.Disjunction(a, b, [])
    with pytest.raises(TypeError):
        araplus.Disjunction(a, b, ["b"])


def test_search_restarts_keep_the_verdict():
    # Random qualitative networks with non-convex labels: restarting after every
    # node (with labels the order learns, so each round differs) decides as the
    # search that never restarts.
    rng = random.Random(20131103)
    atoms = ["b", "bi", "m", "mi", "o", "oi", "s", "si", "d", "di", "f", "fi", "eq"]
    restarted = 0
    for _ in range(60):
        lines = ["dimensions 1"]
        for i in range(8):
            for j in range(i + 1, 8):
                if rng.random() < 0.6:
                    label = [a for a in atoms if rng.random() < 0.5] or ["eq"]
                    lines.append(f"v{i} <{{{','.join(label)}}}> v{j}")
        p = araplus.read("\n".join(lines) + "\n")
        never = araplus.search(p, restart_nodes=0)
        often = araplus.search(p, restart_nodes=1)
        assert never.decided and often.decided
        assert never.consistent == often.consistent
        assert never.stats.restarts == 0
        restarted += often.stats.restarts
        if often.consistent:
            net = araplus.scenario_problem(p, often.scenario).network()
            assert net.add_all(araplus.scenario_problem(p, often.scenario).constraints)
    assert restarted > 10


def test_search_a_scenario_worked_by_hand():
    p = shelf_with_apart()
    r = araplus.search(p)
    # The witness (every point as low as it can be: A = [0,3]) has A before B
    # already, so the scenario is found without a decision.
    assert r and r.consistent and r.decided and r.scenario == [0]
    assert repr(r).startswith("SearchResult(consistent, scenario [0], ")
    s = r.stats
    assert s.nodes == 0 and s.backtracks == 0
    assert set(s.to_dict()) == {"nodes", "backtracks", "backjumps", "nogoods", "pruned",
                                "path_pruned", "forced"}  # the JSON's: no restarts
    # Without path consistency the verdict and scenario are the same.
    plain = araplus.search(p, path_consistency=False)
    assert plain.scenario == r.scenario and plain.stats.path_pruned == 0
    scenario = araplus.scenario_problem(p, r.scenario)
    assert scenario.disjunctions == [] and len(scenario.constraints) == 5
    net = scenario.network()
    assert net.add_all(scenario.constraints)
    assert net.range("A", "x", "start") == Range(0, 0) and net.range("A", "x", "end") == Range(3, 3)
    # Over both scenarios A starts anywhere in [0,0] or [7,9]: the hull is [0,9].
    stats = araplus.SearchStats()
    h = araplus.hull(p, stats=stats)
    assert list(h) == ["Shelf", "A", "B"]
    assert h["A"] == {"x-": Range(0, 9), "x+": Range(3, 12)}
    assert h["B"] == {"x-": Range(4, 4), "x+": Range(6, 6)}
    assert stats.to_dict() != araplus.SearchStats().to_dict()  # the searches it ran
    # The other scenario, asked for: A after B, A- in [7,9].
    after = araplus.scenario_problem(p, [1]).network()
    assert after.add_all(araplus.scenario_problem(p, [1]).constraints)
    assert after.range("A", 0, "start") == Range(7, 9)
    # A of 5 fits only after B: the search is forced there.
    five = araplus.search(shelf_with_apart(5))
    assert five.scenario == [1]
    assert araplus.hull(shelf_with_apart(5))["A"]["x-"] == Range(7, 7)
    # Chronological backtracking decides the same.
    plain = araplus.search(shelf_with_apart(5), forward_checking=False, learning=False)
    assert plain.scenario == [1] and plain.stats.backjumps == 0 and plain.stats.nogoods == 0
    with pytest.raises(araplus.InvalidConstraint):
        araplus.scenario_problem(p, [2])
    with pytest.raises(araplus.InvalidConstraint):
        araplus.scenario_problem(p, [])
    with pytest.raises(TypeError):
        araplus.search(p, True)  # the options are keywords


TIGHT = """dimensions 1
Shelf At[0,0][12,12]
A Size[6,6]
B At[4,4][6,6]
A <d[0,inf)[0,inf)> Shelf
A apart[1] B
Shelf fixed
"""


def test_a_conflict_through_a_disjunction_and_its_recovery():
    # A of 6 fits neither before B (A+ <= 3) nor after it (A- >= 7, A+ <= 12).
    p = araplus.read(TIGHT, "tight.ara")
    r = araplus.search(p)
    assert not r and r.decided and r.scenario == []
    with pytest.raises(araplus.Error, match="no consistent scenario"):
        araplus.hull(p)
    stats = araplus.SearchStats()
    conflict = araplus.irreducible_conflict(p, stats=stats)
    assert [araplus.line_of(p, c) for c in conflict] == [2, 3, 4, 5, 6]
    assert conflict[-1] == araplus.ConstraintRef(True, 0) and not conflict[0].disjunctive
    assert stats.nodes > 0
    # Irreducible: without any one of them the rest has a scenario.
    assert not araplus.search(araplus.subproblem(p, conflict))
    for k in range(len(conflict)):
        assert araplus.search(araplus.subproblem(p, conflict[:k] + conflict[k + 1:]))
    with pytest.raises(araplus.Error, match="is consistent"):
        araplus.irreducible_conflict(araplus.subproblem(p, conflict[1:]))
    with pytest.raises(araplus.InvalidConstraint):
        araplus.line_of(p, araplus.ConstraintRef(True, 1))
    check = araplus.check(p)
    assert not check and check.conflict_axis is None and check.result is None
    assert [c.source.line for c in check.conflict] == [2, 3, 4, 5, 6]
    assert isinstance(check.conflict[-1], araplus.Disjunction)
    assert repr(check) == "CheckResult(inconsistent in every scenario: line 2, line 3, line 4, line 5, line 6)"
    # Recovery is taken on the scenario found without B's observation: A before
    # B, so B moves past A = [0,6] by the gap, to [7,9].
    taken = araplus.recovery_scenario(p)
    assert taken.disjunctions == [] and str(taken.constraints[-1].what.axes[0]) == "b[1,inf)"
    rec = araplus.recover(p)
    assert rec.scenario == [0] and rec.culprits == ["B"]
    assert rec.moves[0]["to"].start == (7,) and rec.moves[0]["to"].end == (9,)
    assert araplus.recommend_recovery(p).culprits == ["B"]
    assert [p.names[o.index] for o in araplus.find_culprits(p).culprits] == ["B"]
    d = rec.to_dict()
    assert d["scenario"] == [{"line": 6, "column": 1, "text": "A apart[1] B", "disjunct": 0,
                              "relation": "<b[1,inf)>"}]
    assert d["placement"]["B"] == {"x-": 7, "x+": 9}


def test_check_and_solve_answer_on_the_scenario_found(source):
    p = araplus.read_file(str(source / "examples/cups-apart.ara"))
    c = araplus.check(p)
    assert c and c.scenario == [0, 0, 0] and c.search.consistent
    assert c["Cup1"]["x-"] == Range(0, 2) and c["Cup3"]["x-"] == Range(20, 22)
    assert c.to_dict()["scenario"][0]["disjunct"] == 0
    s = araplus.solve(p)
    box = {n: s[n] for n in ("Cup1", "Cup2", "Cup3")}
    for x, y in [("Cup1", "Cup2"), ("Cup2", "Cup3"), ("Cup1", "Cup3")]:
        gaps = [box[y].start[k] - box[x].end[k] for k in range(2)] + \
               [box[x].start[k] - box[y].end[k] for k in range(2)]
        assert max(gaps) >= 2
    placement = s.to_dict()["placement"]  # the command line's own, on the same scenario
    assert {n: {f"{'xy'[k]}{e}": float((b.start if e == '-' else b.end)[k])
                for k in range(2) for e in "-+"} for n, b in s.items()} == placement
    assert s.scenario == c.scenario and araplus.describe(p).scenario == c.scenario
    tight = araplus.read_file(str(source / "tests/data/cups-apart-tight.ara"))
    t = araplus.check(tight)
    assert not t and [c.source.line for c in t.conflict] == list(range(2, 12))
    # The convex constraints alone in conflict: answered as without disjunctions.
    convex = araplus.read("A At[0,0][0,0][1,1][1,1]\nA Size[2,2][1,1]\nA apart B\n")
    cc = araplus.check(convex)
    assert not cc and cc.conflict_axis == "x" and [c.source.line for c in cc.conflict] == [1, 2]


def test_random_bad_arguments_to_the_search_raise_and_never_crash():
    rng = random.Random(7)
    p = shelf_with_apart()
    other = Network().add_object("Other")
    ok_errors = (araplus.Error, TypeError, ValueError, KeyError, IndexError, OverflowError)
    raised = 0
    for _ in range(2000):
        q = p.copy()
        v = lambda: rng.choice(BAD)  # noqa: E731
        obj = lambda: rng.choice([p.id(1), p.id(2), other, "A", None, 3])  # noqa: E731
        ref = lambda: araplus.ConstraintRef(rng.random() < 0.5, v())  # noqa: E731
        calls = [
            lambda: q.add(araplus.Disjunction(
                obj(), obj(), [[AxisRelation(rng.choice(["b", "bi", "{b,bi}", "d"]), v())]])),
            lambda: q.add(araplus.Disjunction(obj(), obj(), v())),
            lambda: q.extend([araplus.Disjunction(p.id(1), p.id(2), [["b"]]), v()]),
            lambda: q.add(BoxRelation(obj(), obj(), rng.choice(["{b,bi}", "{}", "{o,d}"]))),
            lambda: araplus.scenario_problem(q, [v()]),
            lambda: araplus.scenario_problem(q, v()),
            lambda: araplus.search(q, node_limit=v()),
            lambda: araplus.search(q, forward_checking=v()),
            lambda: araplus.line_of(q, ref()),
            lambda: araplus.subproblem(q, [ref(), ref()]),
            lambda: araplus.hull(q, stats=v()),
            lambda: araplus.irreducible_conflict(q),
            lambda: setattr(q, "disjunctions", v()),
            lambda: araplus.recovery_scenario(q, v()),
            lambda: araplus._araplus._chosen_disjuncts(q, rng.choice([q, p.copy(), Network().copy()])),
        ]
        before = (len(q.constraints), len(q.disjunctions))
        try:
            rng.choice(calls)()
        except ok_errors:
            raised += 1
            assert (len(q.constraints), len(q.disjunctions)) == before
    assert raised > 800, raised
    assert araplus._araplus._chosen_disjuncts(p, araplus.scenario_problem(p, [1])) == [1]
