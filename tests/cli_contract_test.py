#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The command line's contract as a whole, through the built `ara`: every
command's JSON validates against docs/ara-result.schema.json (on every example,
every test scene and random scenes of the benchmark generator); the text and the
JSON say the same; exact decimals; each command takes only its own options;
every write is checked; `render -o` leaves no half picture; plurals; 1-D words.

    /usr/bin/python3 tests/cli_contract_test.py --ara build/ara --write-scene build/bench/write-scene
"""

import argparse
import glob
import json
import os
import random
import re
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

import jsonschema

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCHEMA_PATH = os.path.join(ROOT, "docs", "ara-result.schema.json")
EXAMPLE = os.path.join(ROOT, "examples", "table-setting.ara")
PLACE_CUP = os.path.join(ROOT, "examples", "place-cup.ara")
SCENES = sorted(glob.glob(os.path.join(ROOT, "examples", "*.ara")) + glob.glob(os.path.join(HERE, "data", "*.ara")))
ARA = "ara"
WRITE_SCENE = None

with open(SCHEMA_PATH, encoding="utf-8") as f:
    SCHEMA = json.load(f)
jsonschema.Draft202012Validator.check_schema(SCHEMA)


def validator(definition):
    return jsonschema.Draft202012Validator(
        {"$schema": SCHEMA["$schema"], "$defs": SCHEMA["$defs"], "$ref": "#/$defs/" + definition})


VALIDATORS = {name: validator(name) for name in ("check", "solve", "describe", "recover", "errors")}


# The reader's warnings (a name used once, names that differ only in case) are
# tested in cli_reader_test.py; the scenes here are small on purpose.
WARNING = re.compile(r"^.*:\d+:\d+: warning: .*\n", re.M)


def without_warnings(err):
    return WARNING.sub("", err)


def run(*args, stdin=None):
    p = subprocess.run([ARA, *args], input=stdin, capture_output=True, timeout=120)
    return p.returncode, p.stdout.decode("utf-8"), without_warnings(p.stderr.decode("utf-8"))


def range_text(r, o):
    """A JSON range and its open flags as the text writes them: `(11,20]`, `(-inf,inf)`."""
    lo = "-inf" if r[0] is None else decimal(r[0])
    hi = "inf" if r[1] is None else decimal(r[1])
    return ("(" if o[0] else "[") + f"{lo},{hi}" + (")" if o[1] else "]")


def decimal(x):
    """A JSON number as the text writes it (`47`, `12.5`)."""
    return str(int(x)) if float(x).is_integer() else repr(float(x))


def listed(names):
    """`a`, `a and b`, `a, b and c`, as the text lists objects."""
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def commands(path):
    """Every command with --json on `path`, as (schema name, arguments)."""
    yield "check", ["check", "--json", path]
    for method in ("centered", "lower", "upper"):
        yield "solve", ["solve", "--json", "--method", method, path]
    yield "describe", ["describe", "--json", path]
    yield "recover", ["recover", "--json", path]


class Case(unittest.TestCase):
    def setUp(self):
        self._dir = tempfile.TemporaryDirectory()
        self.tmp = self._dir.name

    def tearDown(self):
        self._dir.cleanup()

    def write(self, name, text):
        path = os.path.join(self.tmp, name)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        return path

    def answer(self, schema, args):
        """Runs one JSON command; checks exit status against the answer and the schema."""
        code, out, err = run(*args)
        self.assertTrue(out.endswith("\n") and out.count("\n") == 1, (args, out, err))
        j = json.loads(out)
        errors = sorted(VALIDATORS["errors" if code == 2 else schema].iter_errors(j), key=str)
        self.assertEqual([e.message for e in errors], [], (args, out))
        if code != 2:
            if schema == "recover":
                self.assertEqual(code, 1 if not j["consistent"] and not j["culprits"] else 0, args)
            else:
                self.assertEqual(code, 0 if j["consistent"] else 1, args)
        return code, j

    def random_scenes(self, count):
        """Scenes of the benchmark generator, each as written (consistent) and with
        one observation shifted (inconsistent, mostly recoverable)."""
        rng = random.Random(13)
        for seed in range(1, count + 1):
            n = rng.randrange(2, 25)
            text = subprocess.run([WRITE_SCENE, str(n), str(seed)], capture_output=True, text=True,
                                  check=True).stdout
            yield self.write(f"scene{seed}.ara", text)
            lines = text.splitlines()
            ats = [i for i, l in enumerate(lines) if " At[" in l]
            i = ats[rng.randrange(len(ats))]
            shift = rng.choice([-40, 37, 300])
            name, at = lines[i].split(" At", 1)
            lines[i] = name + " At" + re.sub(r"-?\d+", lambda m: str(int(m.group()) + shift), at)
            yield self.write(f"shifted{seed}.ara", "\n".join(lines) + "\n")


class Schema(Case):
    def test_every_example_and_scene(self):
        for path in SCENES:
            for schema, args in commands(path):
                with self.subTest(args=args):
                    self.answer(schema, args)

    def test_random_scenes_of_the_generator(self):
        outcomes = set()
        for path in self.random_scenes(12):
            for schema, args in commands(path):
                with self.subTest(args=args):
                    code, j = self.answer(schema, args)
                    outcomes.add((schema, code))
        # Both answers of every command were seen, so both branches were validated.
        for schema in ("check", "solve", "describe"):
            self.assertLessEqual({(schema, 0), (schema, 1)}, outcomes)
        self.assertIn(("recover", 0), outcomes)

    def test_large_scenes_on_the_sparse_path(self):
        text = subprocess.run([WRITE_SCENE, "2100", "5"], capture_output=True, text=True, check=True).stdout
        path = self.write("large.ara", text)
        code, j = self.answer("check", ["check", "--json", path])
        self.assertEqual((code, len(j["objects"])), (0, 2100))
        # The same scene with a contradiction planted: o0 both before and after o1.
        bad = self.write("large-bad.ara", text + "o0 <b, *> o1\no1 <b, *> o0\n")
        code, j = self.answer("check", ["check", "--json", bad])
        self.assertEqual((code, j["conflict_axis"]), (1, "x"))

    def test_errors_of_every_command(self):
        bad = os.path.join(HERE, "data", "malformed.ara")
        missing = os.path.join(self.tmp, "missing.ara")
        for path in (bad, missing):
            for schema, args in commands(path):
                with self.subTest(args=args):
                    code, j = self.answer(schema, args)
                    self.assertEqual(code, 2)
                    self.assertEqual({e["file"] for e in j["errors"]}, {path})
        code, j = self.answer("solve", ["solve", "--json", "--method", "middle", PLACE_CUP])
        self.assertEqual(j, {"errors": [{"file": PLACE_CUP, "line": None, "column": None,
                                         "message": "unknown method middle: expected centered, lower or upper"}]})

    def test_usage_errors_with_json(self):
        for args, why in [(["check", "--json"], "no file given"),
                          (["check", "--json", EXAMPLE, "--grid", "5"], "unknown option --grid"),
                          (["solve", EXAMPLE, "--json", "--method"], "option --method needs a value")]:
            code, j = self.answer("check", args)
            self.assertEqual((code, j), (2, {"errors": [{"file": None, "line": None, "column": None,
                                                         "message": why}]}), args)

    def test_the_schema_rejects_what_the_contract_does_not_say(self):
        _, j = self.answer("check", ["check", "--json", PLACE_CUP])
        broken = json.loads(json.dumps(j))
        del broken["dimensions"]
        self.assertFalse(VALIDATORS["check"].is_valid(broken))
        broken = json.loads(json.dumps(j))
        broken["objects"]["Cup"]["x-"] = [1]
        self.assertFalse(VALIDATORS["check"].is_valid(broken))
        broken = json.loads(json.dumps(j))
        broken["extra"] = 1
        self.assertFalse(VALIDATORS["check"].is_valid(broken))
        self.assertFalse(VALIDATORS["solve"].is_valid(j))


class Disjunctions(Case):
    """Problems with disjunctions (docs/ara-format.md, Disjunctions): the scenario by
    line, a placement that keeps every `apart`, a conflict through disjunctions."""

    def test_the_cups_apart(self):
        cups = os.path.join(ROOT, "examples", "cups-apart.ara")
        code, j = self.answer("check", ["check", "--json", cups])
        self.assertEqual(code, 0)
        self.assertEqual([(s["line"], s["text"]) for s in j["scenario"]],
                         [(9, "Cup1 apart[2] Cup2"), (10, "Cup2 apart[2] Cup3"), (11, "Cup1 apart[2] Cup3")])
        code, j = self.answer("solve", ["solve", "--json", cups])
        self.assertEqual((code, j["exact"]), (0, True))
        box = j["placement"]
        for a, b in [("Cup1", "Cup2"), ("Cup2", "Cup3"), ("Cup1", "Cup3")]:
            gaps = [box[b][f"{x}-"] - box[a][f"{x}+"] for x in "xy"] + \
                   [box[a][f"{x}-"] - box[b][f"{x}+"] for x in "xy"]
            self.assertGreaterEqual(max(gaps), 2, (a, b, box))
        self.assertEqual(len(j["scenario"]), 3)
        code, j = self.answer("describe", ["describe", "--json", cups])
        self.assertEqual(code, 0)

    def test_hull(self):
        cups = os.path.join(ROOT, "examples", "cups-apart.ara")
        code, j = self.answer("check", ["check", "--hull", "--json", cups])
        self.assertEqual(code, 0)
        self.assertEqual(j["objects"]["Cup1"]["x-"], [0, 2])  # in the scenario found
        self.assertEqual(j["hull"]["Cup1"]["x-"], [0, 22])    # over all scenarios
        self.assertEqual(j["hull"]["Cup3"]["y+"], [8, 10])
        self.assertEqual(list(j)[-2:], ["hull", "hull_open"])
        code, j = self.answer("check", ["check", "--hull", "--json", PLACE_CUP])
        self.assertEqual((j["hull"], j["hull_open"]), (j["objects"], j["objects_open"]))

    def test_a_conflict_through_disjunctions(self):
        tight = os.path.join(HERE, "data", "cups-apart-tight.ara")
        code, j = self.answer("check", ["check", "--json", tight])
        self.assertEqual((code, j["conflict_axis"]), (1, None))
        self.assertEqual([c["line"] for c in j["conflict"]], list(range(2, 12)))
        self.assertTrue(j["conflict"][-1]["words"].startswith("one of these holds: (1) on x, Cup1 is left of Cup3"))
        code, j = self.answer("solve", ["solve", "--json", tight])
        self.assertEqual((code, len(j["conflict"])), (1, 10))
        # Recovery by search: dropping the tray's observation restores a scenario.
        code, j = self.answer("recover", ["recover", "--json", tight])
        self.assertEqual((code, j["culprits"]), (0, ["Tray"]))

    SHELF = os.path.join(HERE, "data", "shelf-apart.ara")

    def test_recover_names_the_scenario_it_is_taken_on(self):
        path = self.SHELF
        code, j = self.answer("recover", ["recover", "--json", path])
        # Without B's observation (the first culprit set) A goes before B, and C
        # after A: the second disjunct of line 8. B then moves past A by the gap.
        self.assertEqual(j["scenario"], [
            {"line": 8, "column": 1, "text": "A apart[1] B", "disjunct": 0, "relation": "<b[1,inf)>"},
            {"line": 9, "column": 1, "text": "C apart A", "disjunct": 1, "relation": "<{mi,bi}>"}])
        self.assertEqual((code, j["culprits"], j["placement"]), (0, ["B"], {"B": {"x-": 7, "x+": 9}}))
        self.assertEqual(list(j)[-1], "scenario")
        _, out, _ = run("recover", path)
        self.assertEqual(out.splitlines()[:6], [
            f"{path}: inconsistent.",
            "Recovery taken on this scenario (2 disjunctive constraints; the disjunct chosen for each):",
            "  line 8: A apart[1] B", "      chosen 1 of 2: <b[1,inf)>",
            "  line 9: C apart A", "      chosen 2 of 2: <{mi,bi}>"])
        # The scenario is check's layout, and when consistent check's own.
        cups = os.path.join(ROOT, "examples", "cups-apart.ara")
        _, rec = self.answer("recover", ["recover", "--json", cups])
        _, check = self.answer("check", ["check", "--json", cups])
        self.assertEqual((rec["consistent"], rec["scenario"]), (True, check["scenario"]))
        _, out, _ = run("recover", cups)
        self.assertEqual(out.splitlines()[1],
                         "Scenario found (3 disjunctive constraints; the disjunct chosen for each):")
        # No recovery: still the scenario, in the schema's "impossible" answer.
        with open(self.SHELF, encoding="utf-8") as f:
            path = self.write("fixed.ara", f.read() + "B fixed\nC fixed\n")
        code, j = self.answer("recover", ["recover", "--json", path])
        self.assertEqual((code, j["culprits"], len(j["scenario"])), (1, [], 2))
        # Without disjunctions, no scenario.
        _, j = self.answer("recover", ["recover", "--json", EXAMPLE])
        self.assertNotIn("scenario", j)

    def test_convex_conflicts_are_answered_as_before(self):
        path = self.write("c.ara", "A At[0,0][0,0][1,1][1,1]\nA Size[2,2][1,1]\nA apart B\n")
        code, j = self.answer("check", ["check", "--json", path])
        self.assertEqual((code, j["conflict_axis"]), (1, "x"))
        self.assertEqual([c["line"] for c in j["conflict"]], [1, 2])


class Uniform(Case):
    def test_key_order_and_dimensions_everywhere(self):
        for path, dims in [(os.path.join(HERE, "data", "lunch-1d.ara"), 1), (PLACE_CUP, 2),
                           (os.path.join(HERE, "data", "shelf-3d.ara"), 3)]:
            order = [f"{a}{s}" for a in "xyz"[:dims] for s in "-+"]
            _, check = self.answer("check", ["check", "--json", path])
            _, solve = self.answer("solve", ["solve", "--json", path])
            _, describe = self.answer("describe", ["describe", "--json", path])
            _, recover = self.answer("recover", ["recover", "--json", path])
            for j in (check, solve, describe, recover):
                self.assertEqual(j["dimensions"], dims, path)
            for name, points in check["objects"].items():
                self.assertEqual(list(points), order)
                self.assertEqual(list(check["objects_open"][name]), order)
                self.assertEqual(list(solve["placement"][name]), order)
            for name, points in solve["regions"].items():
                self.assertEqual(list(points), order)

    def test_recover_carries_what_the_text_shows(self):
        _, j = self.answer("recover", ["recover", "--json", "--rigidity", "reference", "--grid", "1", EXAMPLE])
        self.assertEqual(j["culprits"], ["knife"])
        self.assertEqual((j["movable"], j["fixed"], j["chosen"]), (["fork", "knife"], ["table2"], 1))
        [move] = j["moves"]
        self.assertEqual(move["object"], "knife")
        self.assertEqual(move["observed"], {"x-": [40, 40], "x+": [46, 46], "y-": [10, 10], "y+": [29, 29]})
        self.assertEqual(move["to"], j["placement"]["knife"])
        self.assertEqual(list(j["loose"]), ["Cup"])
        self.assertIs(j["placed_consistent"], True)
        self.assertEqual(j["conflict_axis"], "x")

    def test_exact_decimals(self):
        path = self.write("d.ara", "dimensions 1\nA At[0.000001,0.000001][12.5,12.5]\n"
                                   "B At[999999999.999999,999999999.999999][1000000000,1000000000]\n")
        code, out, _ = run("check", "--json", path)
        self.assertEqual(code, 0)
        self.assertIn('"A": {"x-": [0.000001, 0.000001], "x+": [12.5, 12.5]}', out)
        self.assertIn('"B": {"x-": [999999999.999999, 999999999.999999], "x+": [1000000000, 1000000000]}', out)
        code, out, _ = run("solve", "--json", path)
        self.assertIn('"A": {"x-": 0.000001, "x+": 12.5}', out)
        self.assertNotRegex(out, r"\de-|\.\d{7}|\.0[,}\]]")

    def test_note_codes(self):
        path = self.write("n.ara", "dimensions 1\nA <b> B\nA At[0,0][1,1]\n")
        _, j = self.answer("solve", ["solve", "--json", "--method", "lower", path])
        self.assertEqual(j["notes"], [n["text"] for n in j["note_codes"]])
        # B is framed first, so its ranges are those of the frame.
        self.assertIn({"code": "unattainable", "point": "B.x-", "value": 1, "bound": "infimum",
                       "range": "(1,3)", "text": "B.x- = 1 is the infimum of (1,3), not attainable"},
                      j["note_codes"])
        framed = [n for n in j["note_codes"] if n["code"] == "framed"]
        self.assertEqual(len(framed), 1)
        self.assertEqual((framed[0]["axis"], framed[0]["points"]), ("x", ["B.x-", "B.x+"]))
        self.assertEqual(framed[0]["text"], f"x axis: unbounded points framed to "
                         f"[{decimal(framed[0]['frame'][0])},{decimal(framed[0]['frame'][1])}]: B.x-, B.x+")


    def test_note_codes_off_grid_and_large_scenes(self):
        path = self.write("g.ara", "dimensions 1\nA At[0,0][1,1]\nA <b(0,0.000001)> B\nB Size[1,1]\n")
        _, j = self.answer("solve", ["solve", "--json", path])
        self.assertIs(j["exact"], False)
        [note] = j["note_codes"]
        self.assertEqual((note["code"], note["axis"], note["tied"]), ("off_grid", "x", "line 3: A <b(0,0.000001)> B"))
        self.assertEqual(note["text"], j["notes"][0])
        # A note that names 6000 points is read back whole.
        many = self.write("m.ara", "dimensions 1\n" + "".join(f"O{i} Size[1,2]\n" for i in range(3000)))
        _, j = self.answer("solve", ["solve", "--json", "--method", "lower", many])
        [framed] = [n for n in j["note_codes"] if n["code"] == "framed"]
        self.assertEqual(len(framed["points"]), 6000)
        self.assertEqual(framed["points"][:3], ["O0.x-", "O0.x+", "O1.x-"])


class TextAndJson(Case):
    """The text and the JSON say the same, on examples and random scenes."""

    def compare_check(self, path):
        code, out, _ = run("check", path)
        _, j = self.answer("check", ["check", "--json", path])
        if code == 2:
            return
        if not j["consistent"] and "conflicts" not in j:  # through disjunctive constraints
            self.assertTrue(out.startswith(f"{path}: inconsistent: no scenario"))
            shown = re.findall(r"^  line (\d+): (.*)\n      (.*)$", out, re.M)
            self.assertEqual(shown, [(str(e["line"]), e["text"], e["words"]) for e in j["conflict"]])
            return
        if not j["consistent"]:
            self.assertTrue(out.startswith(f"{path}: inconsistent.\n"))
            self.assertIn(f"the contradiction is on the {j['conflict_axis']} axis", out)
            shown = re.findall(r"^  line (\d+): (.*)\n      (.*)$", out, re.M)
            self.assertEqual(j["conflicts"][0]["constraints"], j["conflict"])
            every = [e for c in j["conflicts"] for e in c["constraints"]]
            self.assertEqual(shown, [(str(e["line"]), e["text"], e["words"]) for e in every])
            amounts = re.findall(r"^By how much: (.*)\.$", out, re.M)
            self.assertEqual(amounts, [c["words"] for c in j["conflicts"]])
            return
        lines = out.splitlines()
        start = next(i for i, l in enumerate(lines) if l.startswith("Admissible range")) + 1
        if "scenario" in j:
            chosen = re.findall(r"^  line (\d+): (.*)\n      chosen (\d+) of \d+: (.*)$", out, re.M)
            self.assertEqual(chosen, [(str(s["line"]), s["text"], str(s["disjunct"] + 1), s["relation"])
                                      for s in j["scenario"]])
            self.assertEqual(lines[start - 1], "Admissible range of every point in this scenario:")
        rows = [l.split() for l in lines[start:]]
        self.assertEqual([r[0] for r in rows], list(j["objects"]))
        for row in rows:
            name = row[0]
            want = []
            for point, r in j["objects"][name].items():
                want += [point, range_text(r, j["objects_open"][name][point])]
            self.assertEqual(row[1:], want, name)

    def compare_solve(self, path, method):
        code, out, _ = run("solve", "--method", method, path)
        code, j = self.answer("solve", ["solve", "--json", "--method", method, path])
        if code == 2:
            return
        if not j["consistent"]:
            # check says the same, then by how much and the other conflicts.
            self.assertTrue(run("check", path)[1].startswith(out))
            return
        lines = out.splitlines()
        dims = j["dimensions"]
        for name, box in j["placement"].items():
            row = next(l.split() for l in lines if l.split()[:1] == [name])
            values = dict(zip(row[1::2], row[2::2]))
            self.assertEqual(values, {k: decimal(v) for k, v in box.items()}, name)
        for name, reg in j["regions"].items():
            opens = j["regions_open"][name]
            texts = {k: range_text(r, opens[k]) for k, r in reg.items()}
            if dims == 1:
                want = f"  {name}"
                line = next(l for l in lines if l.split()[:2] == [name, "start"])
                self.assertEqual(line.split(), [name, "start", texts["x-"], "end", texts["x+"]])
            else:
                line = next(l for l in lines if l.split()[:3] == [name, "lower", "corner"])
                lower = [w for a in "xyz"[:dims] for w in (a, texts[a + "-"])]
                upper = [w for a in "xyz"[:dims] for w in (a, texts[a + "+"])]
                self.assertEqual(line.split(), [name, "lower", "corner", *lower, "upper", "corner", *upper])
        for note in j["notes"]:
            self.assertIn("  " + note + "\n", out)
        self.assertEqual("NOT EXACT" in lines[0], not j["exact"])

    def compare_recover(self, path):
        code, out, _ = run("recover", path)
        code, j = self.answer("recover", ["recover", "--json", path])
        if code == 2:
            return
        if "scenario" in j:  # after the first line, the scenario the recovery is taken on
            first, rest = out.split("\n", 1)
            block = rest.split("\n", 1 + 2 * len(j["scenario"]))
            self.assertEqual(block[0], ("Scenario found" if j["consistent"] else
                                        "Recovery taken on this scenario") +
                             f" ({len(j['scenario'])} disjunctive constraint{'' if len(j['scenario']) == 1 else 's'};"
                             " the disjunct chosen for each):")
            chosen = re.findall(r"^  line (\d+): (.*)\n      chosen (\d+) of \d+: (.*)$",
                                "\n".join(block[1:-1]) + "\n", re.M)
            self.assertEqual(chosen, [(str(s["line"]), s["text"], str(s["disjunct"] + 1), s["relation"])
                                      for s in j["scenario"]])
            out = first + "\n" + block[-1]
        if j["consistent"]:
            self.assertEqual(out, f"{path}: consistent as observed; nothing needs to move.\n")
            return
        shown = re.findall(r"^  line (\d+): (.*)\n      (.*)$", out, re.M)
        self.assertEqual(shown, [(str(e["line"]), e["text"], e["words"]) for e in j["conflict"]])
        if not j["culprits"]:
            self.assertIn("No recovery exists", out)
            return
        rigidities = re.findall(r"^  remove (.*?)\s+rigidity (\S+)(   <- chosen)?$", out, re.M)
        self.assertEqual([(r[0], r[1], bool(r[2])) for r in rigidities],
                         [(listed(c["remove"]), f"{c['rigidity']:.6f}", i == j["chosen"])
                          for i, c in enumerate(j["candidates"])])
        for move in j["moves"]:
            to = move["to"]
            text = ", ".join(f"{a} [{decimal(to[a + '-'])},{decimal(to[a + '+'])}]" for a in "xyz"[:j["dimensions"]])
            self.assertIn(f"put it at   {text}\n", out)
        for name, box in j["loose"].items():
            text = ", ".join(f"{a} [{decimal(box[a + '-'])},{decimal(box[a + '+'])}]" for a in "xyz"[:j["dimensions"]])
            self.assertRegex(out, rf"\n  {re.escape(name)}\s+at {re.escape(text)}\n")
        self.assertEqual(out.endswith("the scene is consistent.\n"), j["placed_consistent"])

    def test_examples(self):
        for path in SCENES:
            with self.subTest(path=path):
                self.compare_check(path)
                for method in ("centered", "lower", "upper"):
                    self.compare_solve(path, method)
                self.compare_recover(path)

    def test_random_scenes(self):
        for path in self.random_scenes(6):
            with self.subTest(path=path):
                self.compare_check(path)
                self.compare_solve(path, "centered")
                self.compare_recover(path)


class Options(Case):
    def test_an_option_of_another_command_is_a_usage_error(self):
        svg = os.path.join(self.tmp, "x.svg")
        for args, why, command in [
            (["check", EXAMPLE, "--grid", "5"], "unknown option --grid", "check"),
            (["solve", EXAMPLE, "--rigidity", "bogus"], "unknown option --rigidity", "solve"),
            (["describe", EXAMPLE, "--method", "lower"], "unknown option --method", "describe"),
            (["recover", EXAMPLE, "-o", svg], "unknown option -o", "recover"),
            (["render", EXAMPLE, "-o", svg, "--grid", "abc"], "--grid requires --recover", "render"),
            (["render", EXAMPLE, "-o", svg, "--json"], "unknown option --json", "render"),
        ]:
            with self.subTest(args=args):
                code, out, err = run(*args)
                self.assertEqual(code, 2)
                # Asked for JSON (even of a command without it): the error as JSON.
                self.assertEqual(out, "" if "--json" not in args else json.dumps(
                    {"errors": [{"file": None, "line": None, "column": None, "message": why}]}) + "\n")
                self.assertTrue(err.startswith(f"ara: {why}\n"), err)
                self.assertIn(f"\nUsage: ara {command} [OPTIONS] FILE\n", err)
                self.assertFalse(os.path.exists(svg))
        code, out, err = run("render", EXAMPLE, "-o", svg, "--recover", "--grid", "abc")
        self.assertEqual((code, out), (2, ""))
        self.assertTrue(err.startswith("ara: invalid --grid abc: "), err)

    def test_help(self):
        code, out, err = run("--help")
        self.assertEqual((code, err), (0, ""))
        self.assertIn("Usage: ara [OPTIONS] SUBCOMMAND", out)
        for command, options in [("check", ["--json", "--strict", "--conflicts", "--hull"]),
                                 ("solve", ["--json", "--method", "--strict"]),
                                 ("describe", ["--json", "--strict"]),
                                 ("recover", ["--json", "--rigidity", "--grid", "--strict", "--place", "--max-candidates", "--timeout"]),
                                 ("render", ["-o", "--solve", "--recover", "--png", "--rigidity", "--grid", "--max-candidates", "--timeout",
                                             "--strict", "--size", "--objects", "--crop", "--slice",
                                             "--labels"])]:
            code, out, err = run(command, "--help")
            self.assertEqual((code, err), (0, ""), command)
            self.assertIn(f"Usage: ara {command} [OPTIONS] FILE", out)
            shown = set(re.findall(r"^  (-[-\w]+)", out, re.M)) - {"-h"}
            self.assertEqual(shown, set(options), command)


class Writes(Case):
    def test_a_full_disk_is_exit_2(self):
        for args in (["check", EXAMPLE], ["check", "--json", PLACE_CUP], ["solve", PLACE_CUP],
                     ["describe", PLACE_CUP], ["recover", EXAMPLE], ["render", PLACE_CUP, "-o", "-"]):
            with self.subTest(args=args), open("/dev/full", "wb") as full:
                p = subprocess.run([ARA, *args], stdout=full, stderr=subprocess.PIPE, timeout=60)
                self.assertEqual((p.returncode, p.stderr.decode()),
                                 (2, "ara: cannot write the answer to standard output: No space left on device\n"))

    def test_a_closed_pipe_is_exit_2(self):
        r, w = os.pipe()
        os.close(r)
        try:
            p = subprocess.run([ARA, "check", EXAMPLE], stdout=w, stderr=subprocess.PIPE, timeout=60)
        finally:
            os.close(w)
        self.assertEqual((p.returncode, p.stderr.decode()),
                         (2, "ara: cannot write the answer to standard output: Broken pipe\n"))

    def test_render_to_standard_output(self):
        code, out, err = run("render", PLACE_CUP, "-o", "-", "--solve")
        self.assertEqual((code, err), (0, ""))
        root = ET.fromstring(out)
        self.assertEqual(root.tag, "{http://www.w3.org/2000/svg}svg")
        self.assertFalse(os.path.exists("-"))
        self.assertEqual(run("render", PLACE_CUP, "-o", "-", "--png"),
                         (2, "", "ara: render --png needs -o OUT.svg, a file, not -\n"))

    def test_render_writes_whole_pictures_only(self):
        out = os.path.join(self.tmp, "out.svg")
        with open(out, "w") as f:
            f.write("old picture")
        code, stdout, err = run("render", PLACE_CUP, "-o", out)
        self.assertEqual((code, stdout, err), (0, f"wrote {out}\n", ""))
        self.assertEqual(os.listdir(self.tmp), ["out.svg"])  # no temporary file left
        ET.parse(out)
        self.assertEqual(oct(os.stat(out).st_mode & 0o777), oct(0o666 & ~current_umask()))
        # A scene that cannot be read leaves the old picture as it was.
        with open(out, "w") as f:
            f.write("old picture")
        bad = self.write("bad.ara", "A <q, b> B\n")
        self.assertEqual(run("render", bad, "-o", out)[0], 2)
        with open(out) as f:
            self.assertEqual(f.read(), "old picture")
        # A directory that does not exist: nothing written, the reason given.
        nowhere = os.path.join(self.tmp, "no", "out.svg")
        self.assertEqual(run("render", PLACE_CUP, "-o", nowhere),
                         (2, "", f"ara: cannot write {nowhere}: No such file or directory\n"))
        # A device is written in place, and its failure reported.
        self.assertEqual(run("render", PLACE_CUP, "-o", "/dev/full"),
                         (2, "", "ara: cannot write /dev/full: No space left on device\n"))
        self.assertEqual(sorted(os.listdir(self.tmp)), ["bad.ara", "out.svg"])


def current_umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


class Words(Case):
    def test_plurals(self):
        one = self.write("one.ara", "A At[5,5][0,0][1,1][1,1]\n")
        code, out, _ = run("check", one)
        self.assertEqual(code, 1)
        self.assertEqual(out, f"{one}: inconsistent.\n"
                              "This constraint cannot hold (the contradiction is on the x axis):\n"
                              "  line 1: A At[5,5][0,0][1,1][1,1]\n"
                              "      A is observed with its lower corner at (5, 0) and its upper corner at (1, 1)\n"
                              "By how much: A.x- must be less than 1; it is observed at 5: more than 4 over.\n")
        single = self.write("single.ara", "A At[0,0][0,0][1,1][1,1]\n")
        self.assertTrue(run("check", single)[1].startswith(f"{single}: consistent (1 object, 1 constraint, 2-D).\n"))
        self.assertTrue(run("solve", single)[1].startswith(
            f"{single}: consistent; centred placement (the paper's Section V) of 1 object, 2-D:\n"))
        self.assertIn("the 1 exactly placed object\n", run("describe", single)[1])
        two = self.write("two.ara", "A At[0,0][0,0][1,1][1,1]\nB Size[1,2][1,2]\n")
        self.assertTrue(run("check", two)[1].startswith(f"{two}: consistent (2 objects, 2 constraints, 2-D).\n"))

    def test_one_dimension_speaks_of_start_and_end(self):
        path = self.write("t.ara", "dimensions 1\nA At[0,0][2,2]\nB Size[1,3]\nA <b> B\n")
        code, out, _ = run("solve", path)
        self.assertEqual(code, 0)
        self.assertIn("Admissible interval of each object not exactly known (start and end ranges):\n", out)
        self.assertRegex(out, r"\n  B\s+start \(2,inf\)  end \(3,inf\)\n")
        self.assertNotIn("corner", out)
        scene = self.write("r.ara", "dimensions 1\na <b[1,1]> b\na At[0,0][1,1]\nb At[5,5][6,6]\na fixed\n")
        code, out, _ = run("recover", scene)
        self.assertEqual(code, 0)
        self.assertIn("  b  observed at x [5,6]\n", out)
        self.assertIn("     admissible: start x- [2,2]; end x+ (2,inf)\n", out)

    def test_an_observation_window_is_shown_as_the_window(self):
        scene = self.write("w.ara", "dimensions 1\na <b[1,1]> b\na At[0,0][1,1]\nb At[5,6][6,7)\na fixed\n")
        code, out, _ = run("recover", scene)
        self.assertEqual(code, 0, out)
        self.assertIn("  b  observed at x- [5,6], x+ [6,7)\n", out)
        _, j = self.answer("recover", ["recover", "--json", scene])
        self.assertEqual((j["moves"][0]["observed"], j["moves"][0]["observed_open"]),
                         ({"x-": [5, 6], "x+": [6, 7]}, {"x-": [False, False], "x+": [False, True]}))


def main():
    global ARA, WRITE_SCENE
    parser = argparse.ArgumentParser()
    parser.add_argument("--ara", required=True)
    parser.add_argument("--write-scene", required=True, help="bench/write-scene, the scene generator")
    args, rest = parser.parse_known_args()
    ARA = os.path.abspath(args.ara)
    WRITE_SCENE = os.path.abspath(args.write_scene)
    unittest.main(argv=[sys.argv[0]] + rest)


if __name__ == "__main__":
    main()
