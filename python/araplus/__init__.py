# SPDX-License-Identifier: MIT
"""araplus: the ARA+ spatial calculus (Mansouri and Pecora 2013) in Python.

The C++ library bound one header at a time (``araplus._araplus``), and the
command line's four answers as value objects: ``check``, ``solve``,
``describe`` and ``recommend_recovery`` take a Problem (read or built in code)
or a Network, and their results' ``to_dict()`` is exactly what
``ara COMMAND --json`` prints for the same input, produced by the command
line's own code. Values go in as int, float, fractions.Fraction, Decimal or
decimal strings, and come out exact, as fractions.Fraction (math.inf for an
infinite end of a Range). See docs/python.md.
"""

from __future__ import annotations

import json as _json
import os as _os

from . import _araplus
from ._araplus import *  # noqa: F401,F403  (the bound library)
from ._araplus import (
    AddResult,
    Network,
    Problem,
    Range,
    problem_of,
)

__all__ = [name for name in dir(_araplus) if not name.startswith("_")] + [
    "CheckResult",
    "SolveResult",
    "DescribeResult",
    "RecoverResult",
    "check",
    "render",
]
__all__ = sorted(set(__all__))

_POINTS = ("-", "+")


def _problem(what, more=()):
    """The problem a command answers: a Problem as it is, a Network as
    ``problem_of(net, more)``."""
    if isinstance(what, Problem):
        if more:
            raise TypeError("`more` goes with a Network, not a Problem")
        return what
    if isinstance(what, Network):
        return problem_of(what, list(more))
    raise TypeError(f"expected a Problem or a Network, not {type(what).__name__}")


def _point_key(problem, axis, side):
    """`x-`, `y+`: the command line's key of a point (axes x, y, z in JSON)."""
    return "xyz"[axis] + _POINTS[side]


class _Answer:
    """What every answer has: the problem it answers, its file name (for the
    text), and to_dict()/text() from the command line's code."""

    _command = ""

    def __init__(self, problem, file, options):
        self.problem = problem
        self.file = file
        self._options = options

    def _run(self, as_json):
        run = getattr(_araplus, "_" + self._command)
        return run(self.problem, self.file, as_json, **self._options)

    def to_dict(self) -> dict:
        """Exactly ``ara COMMAND --json`` on the same problem."""
        return _json.loads(self._run(True)[1])

    def text(self) -> str:
        """Exactly what ``ara COMMAND`` prints on the same problem."""
        return self._run(False)[1]

    @property
    def status(self) -> int:
        """The command line's exit status for this answer (0 yes, 1 no)."""
        return self._run(True)[0]


class _Checked(_Answer):
    """The consistency of the problem's network: `consistent`, and when not,
    `conflict` (the constraints themselves, with their source lines) on axis
    `conflict_axis`.

    With disjunctions the problem is decided by `search` (a SearchResult):
    `scenario` is the disjunct chosen for each disjunction and `network` that
    scenario's; when inconsistent, `conflict` is the one ``ara check`` names
    (the convex constraints' own when they alone conflict, else an irreducible
    set of Constraints and Disjunctions, with `conflict_axis` and `result`
    None)."""

    def __init__(self, problem, file, options):
        super().__init__(problem, file, options)
        self.search = None
        self.scenario = None
        if problem.disjunctions:
            self._decide(problem)
            return
        self.network = problem.network()
        self.result: AddResult = self.network.add_all(problem.constraints)
        self.consistent = bool(self.result)
        self.conflict = [e.constraint for e in self.result.conflicting]
        self.conflict_axis = (
            problem.axis_names[self.result.conflict_axis] if not self.consistent else None
        )

    def _decide(self, problem):
        self.search = _araplus.search(problem)
        self.consistent = self.search.consistent
        if self.consistent:
            self.scenario = list(self.search.scenario)
            taken = _araplus.scenario_problem(problem, self.scenario)
            self.network = taken.network()
            self.result = self.network.add_all(taken.constraints)
            self.conflict, self.conflict_axis = [], None
            return
        convex = problem.copy()
        convex.disjunctions = []
        self.network = convex.network()
        self.result = self.network.add_all(convex.constraints)
        if not self.result:
            self.conflict = [e.constraint for e in self.result.conflicting]
            self.conflict_axis = problem.axis_names[self.result.conflict_axis]
            return
        self.network, self.result = problem.network(), None
        self.conflict = [
            problem.disjunctions[c.index] if c.disjunctive else problem.constraints[c.index]
            for c in _araplus.irreducible_conflict(problem)
        ]
        self.conflict_axis = None

    def __bool__(self):
        return self.consistent

    def _conflict_repr(self):
        lines = ", ".join(
            f"line {c.source.line}" if c.source else repr(c) for c in self.conflict
        )
        if self.conflict_axis is None:
            return f"inconsistent in every scenario: {lines}"
        return f"inconsistent on {self.conflict_axis}: {lines}"


class CheckResult(_Checked):
    """``ara check``: consistency and the admissible range of every point.

    A mapping from object names to ``{"x-": Range, "x+": Range, ...}`` (with
    disjunctions, in the scenario found). With `hull` (``ara check --hull``),
    `hull` has the same shape: every point's range over all scenarios."""

    _command = "check"

    def __init__(self, problem, file="<input>", hull=False):
        super().__init__(problem, file, {"hull": hull})
        self.ranges: dict[str, dict[str, Range]] = {}
        self.hull: dict[str, dict[str, Range]] | None = None
        if self.consistent:
            for o in problem:
                self.ranges[problem.name(o)] = {
                    _point_key(problem, a, s): self.network.range(o, a, side)
                    for a in range(problem.dimensions)
                    for s, side in enumerate(("start", "end"))
                }
            if hull:
                self.hull = _araplus.hull(problem) if problem.disjunctions else self.ranges

    def __iter__(self):
        return iter(self.ranges)

    def __getitem__(self, name):
        return self.ranges[name]

    def __len__(self):
        return len(self.ranges)

    def items(self):
        return self.ranges.items()

    def __repr__(self):
        if not self.consistent:
            return f"CheckResult({self._conflict_repr()})"
        body = ", ".join(
            f"{n}: " + " ".join(f"{k} {r}" for k, r in pts.items()) for n, pts in self.items()
        )
        return f"CheckResult(consistent, {{{body}}})"


class SolveResult(_Checked):
    """``ara solve``: one placement of every object (`solution`, a mapping from
    names to Boxes), and the admissible region of each object not exactly known."""

    _command = "solve"

    def __init__(self, problem, method="centered", file="<input>"):
        super().__init__(problem, file, {"method": str(method).split(".")[-1]})
        self.solution = None
        self.regions = {}
        if self.consistent:
            self.solution = _araplus.solve(self.network, method)
            for o in problem:
                if not self.network.is_exact(o):
                    self.regions[problem.name(o)] = _araplus.region(self.network, o)

    @property
    def exact(self):
        return self.solution.exact if self.solution else False

    @property
    def notes(self):
        return self.solution.notes if self.solution else []

    def __iter__(self):
        return iter(self.solution or [])

    def __getitem__(self, name):
        if self.solution is None:
            raise KeyError(name)
        return self.solution[name]

    def __len__(self):
        return len(self.solution) if self.solution else 0

    def items(self):
        return self.solution.items() if self.solution else []

    def __repr__(self):
        if not self.consistent:
            return f"SolveResult({self._conflict_repr()})"
        return f"SolveResult({self.solution!r})"


class DescribeResult(_Checked):
    """``ara describe``: the atomic relation between each pair of exactly placed
    objects (`relations`, iterated), and the exact objects' names (`exact`)."""

    _command = "describe"

    def __init__(self, problem, file="<input>"):
        super().__init__(problem, file, {})
        self.relations = _araplus.describe(self.network) if self.consistent else []
        self.exact = [problem.name(o) for o in problem if self.consistent and self.network.is_exact(o)]

    def __iter__(self):
        return iter(self.relations)

    def __len__(self):
        return len(self.relations)

    def __repr__(self):
        if not self.consistent:
            return f"DescribeResult({self._conflict_repr()})"
        return "DescribeResult([" + ", ".join(str(r) for r in self.relations) + "])"


class RecoverResult(_Answer):
    """``ara recover``: the culprits to move, every candidate set with its
    rigidity, and where to put each culprit (`moves`); `recovery` is the
    library's Recovery (repaired network, centred solution). With disjunctions
    the recovery is taken on one scenario (`recovery_scenario`): `scenario` is
    the disjunct chosen for each disjunction (None without)."""

    _command = "recover"

    def __init__(self, problem, rigidity="pairwise", grid=None, file="<input>"):
        super().__init__(problem, file, {"rigidity": rigidity, "grid": grid})
        self.scenario = None
        taken = problem
        if problem.disjunctions:
            taken = _araplus.recovery_scenario(problem)
            self.scenario = _araplus._chosen_disjuncts(problem, taken)
        self.recovery = _araplus.recommend_recovery(taken, rigidity, 0 if grid is None else grid)

    outcome = property(lambda self: self.recovery.outcome)
    culprits = property(lambda self: self.recovery.culprits)
    candidates = property(lambda self: self.recovery.candidates)
    moves = property(lambda self: self.recovery.moves)
    solution = property(lambda self: self.recovery.solution)
    repaired = property(lambda self: self.recovery.repaired)

    def __bool__(self):
        return self.outcome != "impossible"

    def __iter__(self):
        return iter(self.culprits)

    def __repr__(self):
        return f"RecoverResult({self.recovery!r})"


def check(what, more=(), *, file="<input>", hull=False) -> CheckResult:
    """``ara check`` on a Problem (or a Network and constraints to add); with
    `hull`, ``ara check --hull``."""
    return CheckResult(_problem(what, more), file, hull)


def solve(what, method="centered", *, more=(), file="<input>"):
    """On a Network alone: the library's solve (a Solution). On a Problem (or a
    Network with `more`): ``ara solve`` as a SolveResult."""
    if isinstance(what, Network) and not more:
        return _araplus.solve(what, method)
    return SolveResult(_problem(what, more), method, file)


def describe(what, *, more=(), file="<input>"):
    """On a Network alone: the library's describe (a list of PairRelation). On a
    Problem: ``ara describe`` as a DescribeResult."""
    if isinstance(what, Network) and not more:
        return _araplus.describe(what)
    return DescribeResult(_problem(what, more), file)


def recover(what, more=(), *, rigidity="pairwise", grid=None, file="<input>") -> RecoverResult:
    """``ara recover`` on a Problem, or on a Network and the constraints it
    refused (``problem_of(net, more)``): every option of the command."""
    return RecoverResult(_problem(what, more), rigidity, grid, file)


def render(
    what,
    path=None,
    *,
    more=(),
    solve=False,
    recover=False,
    rigidity="pairwise",
    grid=None,
    png=False,
    file="<input>",
):
    """``ara render``: the SVG as a string (no `path`), or written to `path`
    (checked; with `png`, also PATH.png through rsvg-convert)."""
    p = _problem(what, more)
    output = "-" if path is None else _os.fspath(path)
    status, out = _araplus._render(p, file, output, solve, recover, rigidity, grid, png)
    return out if path is None else status
