# SPDX-License-Identifier: MIT
# to_dict() is exactly `ara COMMAND --json`: on every example and on 200 random
# scenes of the benchmark generator, for check, solve (three methods), describe
# and recover (both rigidities, with and without a grid). Also the text answers,
# the pictures, and the malformed inputs of the reader's tests (same messages).
# And the search's bindings (search, hull, irreducible_conflict,
# recovery_scenario) against `ara check --hull` and `ara recover --json` on 100
# random variants of examples/cups-apart.ara.
import ast
import collections
import decimal
import json
import math
import pathlib
import random
import re
import subprocess
from fractions import Fraction

import pytest

import araplus

SOURCE = None


def run(ara, *args, cwd=None):
    return subprocess.run([ara, *args], capture_output=True, text=True, cwd=cwd)


def cli_json(ara, *args):
    r = run(ara, *args, "--json")
    assert r.returncode in (0, 1), r.stderr
    return r.returncode, json.loads(r.stdout)


def examples():
    root = pathlib.Path(__import__("os").environ["ARAPLUS_SOURCE"])
    files = (sorted(root.glob("examples/*.ara")) + sorted(root.glob("examples/cookbook/*.ara")) +
             sorted(root.glob("tests/data/*.ara")))
    return [f for f in files if f.name not in MALFORMED]


# The test inputs that do not read: checked against the CLI's messages below.
MALFORMED = ("malformed.ara",)


COMMANDS = [
    ("check", [], lambda p, f: araplus.check(p, file=f)),
    ("check", ["--hull"], lambda p, f: araplus.check(p, file=f, hull=True)),
    ("solve", [], lambda p, f: araplus.solve(p, file=f)),
    ("solve", ["--method", "lower"], lambda p, f: araplus.solve(p, "lower", file=f)),
    ("solve", ["--method", "upper"], lambda p, f: araplus.solve(p, "upper", file=f)),
    ("describe", [], lambda p, f: araplus.describe(p, file=f)),
    ("recover", [], lambda p, f: araplus.recover(p, file=f)),
    (
        "recover",
        ["--rigidity", "reference", "--grid", "1"],
        lambda p, f: araplus.recover(p, rigidity="reference", grid=1, file=f),
    ),
]


def same_answers(ara, path, commands=COMMANDS, text=True):
    p = araplus.read_file(str(path))
    for command, options, python in commands:
        status, expected = cli_json(ara, command, *options, str(path))
        answer = python(p, str(path))
        assert answer.to_dict() == expected, (command, options, path)
        assert answer.status == status
        if text:
            r = run(ara, command, *options, str(path))
            assert answer.text() == r.stdout, (command, options, path)


@pytest.mark.parametrize("path", examples(), ids=lambda p: p.name)
def test_every_example_gives_the_cli_json_and_text(ara, path):
    same_answers(ara, path)


@pytest.mark.parametrize("path", examples(), ids=lambda p: p.name)
def test_every_example_renders_the_cli_svg(ara, path, tmp_path):
    p = araplus.read_file(str(path))
    for flags, kw in [([], {}), (["--solve"], {"solve": True}), (["--recover"], {"recover": True})]:
        r = run(ara, "render", str(path), "-o", "-", *flags)
        assert araplus.render(p, file=str(path), **kw) == r.stdout
        out = tmp_path / "scene.svg"
        assert araplus.render(p, out, file=str(path), **kw) == r.returncode
        assert out.read_text() == r.stdout


def test_200_random_scenes_give_the_cli_json(ara, write_scene, tmp_path):
    quick = [c for c in COMMANDS if c[1] != ["--method", "upper"]]
    for seed in range(200):
        n = 3 + seed % 10
        path = tmp_path / f"scene-{seed}.ara"
        scene = subprocess.run(
            [write_scene, str(n), str(seed)], capture_output=True, text=True, check=True
        )
        path.write_text(scene.stdout)
        same_answers(ara, path, quick, text=False)


def cpp_literals(call, source):
    """The first argument of every `call("...")` in the reader's C++ tests, as text."""
    out = []
    for m in re.finditer(re.escape(call) + r"\(\s*((?:\"(?:[^\"\\]|\\.)*\"\s*)+)[,)]", source):
        parts = re.findall(r"\"((?:[^\"\\]|\\.)*)\"", m.group(1))
        text = "".join(parts)
        if "\\x" in text or "\\0" in text:
            continue  # byte escapes: C++ and Python read them differently
        out.append(ast.literal_eval('"' + text + '"'))
    return out


def reader_malformed_inputs():
    root = pathlib.Path(__import__("os").environ["ARAPLUS_SOURCE"])
    source = (root / "tests/reader-test.cpp").read_text()
    texts = cpp_literals(" error", source) + cpp_literals(" errors", source)
    texts += cpp_literals("(error", source) + cpp_literals("(errors", source)
    return sorted(set(texts))


def test_reader_malformed_inputs_raise_with_the_cli_messages(ara, tmp_path):
    texts = reader_malformed_inputs()
    assert len(texts) > 50
    checked = 0
    for text in texts:
        (tmp_path / "t.ara").write_text(text)
        r = run(ara, "check", "t.ara", cwd=tmp_path)
        if r.returncode != 2:
            continue  # reads, with these options (a strict-only case)
        with pytest.raises(araplus.ParseError) as e:
            araplus.read(text, "t.ara")
        got = [str(d) for d in e.value.diagnostics]
        assert got == r.stderr.splitlines(), text
        assert str(e.value) == got[0]
        for d in e.value.diagnostics:
            assert d.file == "t.ara" and d.line >= 1 and d.column >= 0 and d.message
        checked += 1
    assert checked > 50


@pytest.mark.parametrize("name", MALFORMED)
def test_the_malformed_example_files(ara, source, name):
    path = str(source / "tests/data" / name)
    r = run(ara, "check", path)
    with pytest.raises(araplus.ParseError) as e:
        araplus.read_file(path)
    assert [str(d) for d in e.value.diagnostics] == r.stderr.splitlines()


def cups_variant(rng, source):
    """examples/cups-apart.ara with a random tray, cup sizes and gaps, and
    sometimes Cup2 observed (of its size, or not): some fit, some do not."""
    lines = (source / "examples/cups-apart.ara").read_text().splitlines()
    w, h = rng.randint(16, 34), rng.randint(6, 20)
    out, size = [], {}
    for line in lines:
        if line.startswith("#"):
            pass
        elif line.startswith("Tray At"):
            line = f"Tray At[0,0][0,0][{w},{w}][{h},{h}]"
        elif " Size" in line:
            name, sx, sy = line.split(" ")[0], rng.randint(3, 9), rng.randint(3, 9)
            size[name] = (sx, sy)
            line = f"{name} Size[{sx},{sx}][{sy},{sy}]"
        elif " apart" in line:
            a, _, b = line.split(" ")
            line = f"{a} apart{rng.choice(['', '[0]', '[1]', '[2]', '[3]'])} {b}"
        out.append(line)
    if rng.random() < 0.5:
        sx, sy = size["Cup2"] if rng.random() < 0.8 else (2, 2)
        x, y = rng.randint(0, w - sx), rng.randint(0, max(0, h - sy))
        out.append(f"Cup2 At[{x},{x}][{y},{y}][{x + sx},{x + sx}][{y + sy},{y + sy}]")
    out.append("Tray fixed")
    return "\n".join(out) + "\n"


def json_range(r):
    lo = None if r.lo == -math.inf else r.lo
    hi = None if r.hi == math.inf else r.hi
    return [lo, hi], [r.lo_open, r.hi_open]


def exact_json(ara, *args):
    r = run(ara, *args, "--json")
    assert r.returncode in (0, 1), r.stderr
    return json.loads(r.stdout, parse_float=lambda s: Fraction(decimal.Decimal(s)))


def test_search_hull_conflict_and_recovery_scenario_give_the_cli_json(ara, source, tmp_path):
    rng = random.Random(10)
    kinds = collections.Counter()
    for i in range(100):
        path = tmp_path / f"cups-{i}.ara"
        path.write_text(cups_variant(rng, source))
        p = araplus.read_file(str(path))
        r = araplus.search(p)
        j = exact_json(ara, "check", "--hull", str(path)) if r else exact_json(ara, "check", str(path))
        assert r.consistent == j["consistent"], path.read_text()
        if r:
            kinds["consistent"] += 1
            assert r.scenario == [s["disjunct"] for s in j["scenario"]]
            assert r.stats.to_dict() == j["search"]
            check = araplus.check(p)
            for name, points in check.items():
                for key, rng_ in points.items():
                    assert json_range(rng_) == (j["objects"][name][key], j["objects_open"][name][key])
            assert araplus.check(p, hull=True).hull == araplus.hull(p)
            for name, points in araplus.hull(p).items():
                for key, rng_ in points.items():
                    assert json_range(rng_) == (j["hull"][name][key], j["hull_open"][name][key])
        elif "conflicts" in j:
            kinds["convex conflict"] += 1
            assert [c.source.line for c in araplus.check(p).conflict] == [c["line"] for c in j["conflict"]]
        else:
            kinds["disjunctive conflict"] += 1
            stats = araplus.SearchStats()
            lines = [araplus.line_of(p, c) for c in araplus.irreducible_conflict(p, stats)]
            assert lines == [c["line"] for c in j["conflict"]]
            assert stats.to_dict() == j["search"]
        rec = exact_json(ara, "recover", str(path))
        taken = araplus.recovery_scenario(p)
        chosen = [taken.constraints[len(p.constraints) + k].what.axes for k in range(len(p.disjunctions))]
        assert [tuple(map(str, c)) for c in chosen] == \
            [tuple(map(str, p.disjunctions[k].disjuncts[s["disjunct"]]))
             for k, s in enumerate(rec["scenario"])]
        assert araplus.recover(p).scenario == [s["disjunct"] for s in rec["scenario"]]
        assert araplus.recover(p).culprits == rec["culprits"]
    assert min(kinds.values()) >= 5 and len(kinds) == 3, kinds
