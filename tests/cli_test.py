#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""`ara check` end to end, through the built executable, against the format
contract (docs/ara-format.md): the paper's scene and its variants with bounds
derived by hand, text and JSON output, exit codes, standard input, and every
kind of malformed input.

    /usr/bin/python3 tests/cli_test.py --ara build/ara
"""

import argparse
import json
import os
import random
import re
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
EXAMPLE = os.path.join(ROOT, "examples", "table-setting.ara")
PRINTED = os.path.join(HERE, "data", "table-setting-as-printed.ara")
DATA = os.path.join(HERE, "data")
ARA = "ara"  # set from --ara

UNKNOWN = "expected one of b, bi, m, mi, o, oi, s, si, d, di, f, fi, eq, a set {...} or *"


# The reader's warnings (a name used once, names that differ only in case) are
# tested in cli_reader_test.py; the scenes here are small on purpose.
WARNING = re.compile(r"^.*:\d+:\d+: warning: .*\n", re.M)


def without_warnings(err):
    return WARNING.sub("", err)


def run(*args, stdin=b""):
    """Runs ara; returns (exit status, stdout, stderr) with the outputs as text."""
    p = subprocess.run([ARA, *args], input=stdin, capture_output=True, timeout=60)
    # Whatever the input, ara writes valid UTF-8.
    return p.returncode, p.stdout.decode("utf-8"), without_warnings(p.stderr.decode("utf-8"))


def source_text(line):
    """A line as the conflict quotes it: without its comment and outer blanks."""
    return line.split("#", 1)[0].strip()


def error_json(path, error):
    """`LINE:COLUMN: error: MESSAGE` of `path` as the contract's JSON error."""
    line, column, message = re.fullmatch(r"(\d+):(\d+): error: (.*)", error, re.S).groups()
    return {"file": path, "line": int(line), "column": int(column), "message": message}


def exact(lo, hi):
    return {"x-": [lo[0], lo[0]], "x+": [hi[0], hi[0]], "y-": [lo[1], lo[1]], "y+": [hi[1], hi[1]]}


TABLE = exact((0, 0), (100, 100))
FORK_SEEN = exact((31, 11), (37, 30))
KNIFE_SEEN = exact((40, 10), (46, 29))


class Case(unittest.TestCase):
    def setUp(self):
        self._dir = tempfile.TemporaryDirectory()
        self.tmp = self._dir.name

    def tearDown(self):
        self._dir.cleanup()

    def write(self, name, content):
        path = os.path.join(self.tmp, name)
        with open(path, "wb") as f:
            f.write(content if isinstance(content, bytes) else content.encode("utf-8"))
        return path

    def example_without(self, *prefixes, source=EXAMPLE):
        """The example with every line that starts with one of `prefixes` dropped;
        its `objects` statement becomes a blank line, so that objects are declared
        by first use and the lines keep their numbers."""
        with open(source, encoding="utf-8") as f:
            lines = f.read().splitlines(keepends=True)
        kept = [l for l in lines if not any(l.startswith(p) for p in prefixes)]
        self.assertEqual(len(lines) - len(kept), len(prefixes))
        kept = ["\n" if l.startswith("objects ") else l for l in kept]
        return self.write("variant.ara", "".join(kept))

    def check_json(self, path, status):
        code, out, err = run("check", "--json", path)
        self.assertEqual((code, err), (status, ""), out)
        self.assertTrue(out.endswith("}\n") and out.count("\n") == 1, out)
        return json.loads(out, object_pairs_hook=self.no_duplicates)

    @staticmethod
    def no_duplicates(pairs):
        keys = [k for k, _ in pairs]
        assert len(keys) == len(set(keys)), keys
        return dict(pairs)

    def assert_consistent(self, path, objects):
        result = self.check_json(path, 0)
        # `dimensions` and `objects_open` were added beside the first contract's keys.
        self.assertEqual(list(result), ["consistent", "dimensions", "objects", "objects_open"])
        self.assertIs(result["consistent"], True)
        # Objects in order of first use, points in the contract's order.
        self.assertEqual(list(result["objects"]), list(objects))
        for name, points in objects.items():
            self.assertEqual(list(result["objects"][name]), list(points), name)
            self.assertEqual(result["objects"][name], points, name)
        return result

    def assert_conflict(self, path):
        """`path` is inconsistent; its conflict quotes source lines that are
        inconsistent on their own. Returns the conflict."""
        result = self.check_json(path, 1)
        self.assertEqual(list(result), ["consistent", "dimensions", "conflict", "conflict_axis",
                                        "conflicts"])
        self.assertIs(result["consistent"], False)
        # The first of every conflict is the conflict, with the same axis.
        self.assertEqual(result["conflicts"][0]["constraints"], result["conflict"])
        self.assertEqual(result["conflicts"][0]["axis"], result["conflict_axis"])
        conflict = result["conflict"]
        self.assertGreater(len(conflict), 0)
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
        for entry in conflict:
            self.assertEqual(list(entry), ["line", "column", "text", "words"])
            self.assertIsInstance(entry["line"], int)
            self.assertEqual(entry["text"], source_text(lines[entry["line"] - 1]))
        numbers = [e["line"] for e in conflict]
        self.assertEqual(numbers, sorted(set(numbers)))
        # Just those lines, under the same `dimensions`, are inconsistent again.
        header = [l for l in lines if source_text(l).startswith("dimensions ")][:1]
        subset = self.write("subset.ara", "\n".join(header + [e["text"] for e in conflict]) + "\n")
        again = self.check_json(subset, 1)
        self.assertIs(again["consistent"], False)
        self.assertLessEqual({e["text"] for e in again["conflict"]}, {e["text"] for e in conflict})
        return conflict

    def assert_bad_input(self, content, *errors, name="bad.ara", modes=([], ["--json"])):
        """`content` does not read: exit 2, exactly `errors` on stderr, with and
        without --json (or in the given `modes`); nothing on stdout without
        --json, the same errors as one JSON object with it."""
        path = self.write(name, content)
        want = "".join(f"{path}:{e}\n" for e in errors)
        for extra in modes:
            code, out, err = run("check", *extra, path)
            self.assertEqual((code, out if not extra else ""), (2, ""), extra)
            self.assertEqual(err, want, extra)
            if extra:
                self.assertEqual(json.loads(out), {"errors": [error_json(path, e) for e in errors]})


class TableSetting(Case):
    """The paper's Section VII scene, corrected (examples/table-setting.ara)."""

    def test_example_is_inconsistent_and_the_conflict_holds_on_its_own(self):
        conflict = self.assert_conflict(EXAMPLE)
        texts = [e["text"] for e in conflict]
        # Dropping either observation makes the scene consistent, so every
        # inconsistent subset holds both.
        self.assertIn("fork   At[31,31][11,11][37,37][30,30]", texts)
        self.assertIn("knife  At[40,40][10,10][46,46][29,29]", texts)
        self.assertIn("Fork  <b[10,15], di> Cup", texts)  # the comment is not quoted
        self.assertIn("Knife <bi[10,15], di> Cup", texts)

    def test_text_names_the_conflict_in_words(self):
        code, out, err = run("check", EXAMPLE)
        self.assertEqual((code, err), (1, ""))
        self.assertTrue(out.startswith(EXAMPLE + ": inconsistent.\n"), out)
        conflict = self.check_json(EXAMPLE, 1)["conflict"]
        self.assertIn(f"These {len(conflict)} constraints cannot all hold at once", out)
        for e in conflict:
            self.assertIn(f"line {e['line']}: {e['text']}\n", out)
        self.assertEqual(len(re.findall(r"^  line \d+: ", out, re.M)), len(conflict))
        for words in [
            "Fork is left of Cup with Cup.x- - Fork.x+ in [10,15]",
            "Knife is right of Cup with Knife.x- - Cup.x+ in [10,15]",
            "fork is observed with its lower corner at (31, 11) and its upper corner at (37, 30)",
            "knife is observed with its lower corner at (40, 10) and its upper corner at (46, 29)",
            "fork coincides with Fork",
            "knife coincides with Knife",
        ]:
            self.assertIn(words, out)

    def test_without_the_knifes_observation(self):
        path = self.example_without("knife  At")
        knife = {"x-": [61, 74], "x+": [65, 82], "y-": [5, 20], "y+": [23, 44]}
        self.assert_consistent(path, {
            "Fork": FORK_SEEN, "Table": TABLE, "Knife": knife,
            "Cup": {"x-": [47, 52], "x+": [51, 59], "y-": [11, 20], "y+": [15, 27]},
            "fork": FORK_SEEN, "table2": TABLE, "knife": knife,  # in order of first use
        })
        code, out, err = run("check", path)
        self.assertEqual((code, err), (0, ""))
        self.assertTrue(out.startswith(path + ": consistent (7 objects, 13 constraints, 2-D).\n"), out)
        # Open ends show in the text: the cup starts strictly above the fork's foot.
        cup = next(l for l in out.splitlines() if l.split()[:1] == ["Cup"])
        self.assertEqual(cup.split(), ["Cup", "x-", "[47,52]", "x+", "[51,59]", "y-", "(11,20]", "y+", "(15,27]"])

    def test_without_the_forks_observation(self):
        path = self.example_without("fork   At")
        fork = {"x-": [5, 12], "x+": [9, 16], "y-": [5, 20], "y+": [23, 44]}
        self.assert_consistent(path, {
            "Fork": fork, "Table": TABLE, "Knife": KNIFE_SEEN,
            "Cup": {"x-": [19, 26], "x+": [25, 30], "y-": [10, 20], "y+": [14, 27]},
            "knife": KNIFE_SEEN, "table2": TABLE, "fork": fork,
        })

    def test_without_both_observations(self):
        path = self.example_without("fork   At", "knife  At")
        fork = {"x-": [5, 63], "x+": [9, 67], "y-": [5, 20], "y+": [23, 44]}
        knife = {"x-": [33, 91], "x+": [37, 95], "y-": [5, 20], "y+": [23, 44]}
        self.assert_consistent(path, {
            "Fork": fork, "Table": TABLE, "Knife": knife,
            "Cup": {"x-": [19, 77], "x+": [23, 81], "y-": [5, 20], "y+": [9, 27]},
            "table2": TABLE, "fork": fork, "knife": knife,
        })

    def test_printed_version_is_inconsistent_even_without_observations(self):
        self.assert_conflict(PRINTED)
        path = self.example_without("fork   At", "knife  At", "table2 At", source=PRINTED)
        conflict = self.assert_conflict(path)
        self.assertFalse([e for e in conflict if " At[" in e["text"]], conflict)
        # The fork, 18-24 tall, does not fit inside a cup at most 7 tall.
        self.assertIn("Fork  <b[10,15], d> Cup", [e["text"] for e in conflict])
        code, out, _ = run("check", path)
        self.assertEqual(code, 1)
        self.assertIn("y axis", out)
        self.assertIn("Fork lies strictly inside Cup", out)

    def test_text_copied_from_the_pdf_reads_the_same(self):
        with open(PRINTED, encoding="utf-8") as f:
            ascii_text = f.read()
        lines = []
        for line in ascii_text.splitlines():
            code, hash_, comment = line.partition("#")
            lines.append(code.replace("<", "\u27e8").replace(">", "\u27e9").replace("+inf", "+\u221e")
                         .replace("inf", "\u221e") + hash_ + comment)
        pdf = self.write("pdf.ara", "\r\n".join(lines))
        self.assertIn("\u27e8d[5,\u221e)[5,\u221e), d[5,20][5,\u221e)\u27e9", "\n".join(lines))
        want = [e["line"] for e in self.check_json(PRINTED, 1)["conflict"]]
        self.assertEqual([e["line"] for e in self.assert_conflict(pdf)], want)


class OtherScenes(Case):
    def test_three_dimensions(self):
        path = os.path.join(DATA, "shelf-3d.ara")
        self.assert_consistent(path, {
            "Shelf": {"x-": [0, 0], "x+": [100, 100], "y-": [0, 0], "y+": [40, 40], "z-": [0, 0], "z+": [2, 2]},
            "Book": {"x-": [10, 87], "x+": [13, 90], "y-": [0, 20], "y+": [20, 40], "z-": [2, 2], "z+": [27, 27]},
        })
        code, out, _ = run("check", path)
        self.assertEqual(code, 0)
        self.assertIn("(2 objects, 3 constraints, 3-D)", out)

    def test_one_dimension_with_decimals(self):
        self.assert_consistent(os.path.join(DATA, "lunch-1d.ara"), {
            "Talk": {"x-": [10, 10], "x+": [12, 12]},
            "Lunch": {"x-": [12, 12], "x+": [13, 13.5]},
            "Coffee": {"x-": [12.25, 13], "x+": [12.25, 13]},
        })

    def test_strict_and_non_strict_are_kept_apart(self):
        conflict = self.assert_conflict(self.write("s.ara", "dimensions 1\nA <m> B\n# b is strict\n A\t<b> B\n"))
        self.assertEqual([(e["line"], e["text"]) for e in conflict], [(2, "A <m> B"), (4, "A\t<b> B")])
        self.assertEqual([e["column"] for e in conflict], [1, 2])
        self.assert_consistent(self.write("w.ara", "dimensions 1\nA <b[0,5]> B\nA <m> B\n"), {
            "A": {"x-": [None, None], "x+": [None, None]},
            "B": {"x-": [None, None], "x+": [None, None]},
        })
        conflict = self.assert_conflict(self.write("2d.ara", "A <m, *> B\nA <b, *> B\n"))
        self.assertEqual([e["line"] for e in conflict], [1, 2])

    def test_unbounded_points_are_null(self):
        result = self.assert_consistent(self.write("u.ara", "A At[0,0][0,0][1,inf)[1,inf)\n"), {
            "A": {"x-": [0, 0], "x+": [1, None], "y-": [0, 0], "y+": [1, None]},
        })
        self.assertIn('"x+": [1, null]', json.dumps(result))

    def test_empty_file_is_consistent(self):
        self.assertEqual(self.check_json(self.write("e.ara", "# nothing\n\n"), 0),
                         {"consistent": True, "dimensions": 2, "objects": {}, "objects_open": {}})


class Input(Case):
    def test_standard_input(self):
        with open(EXAMPLE, "rb") as f:
            text = f.read()
        code, out, err = run("check", "--json", "-", stdin=text)
        self.assertEqual((code, err), (1, ""))
        self.assertEqual(json.loads(out), self.check_json(EXAMPLE, 1))
        code, out, err = run("check", "-", stdin=b"A <b, b> B\n")
        self.assertEqual((code, err), (0, ""))
        self.assertIn("consistent (2 objects, 1 constraint, 2-D)", out)  # issue 14: plurals
        code, out, err = run("check", "-", stdin=b"A <q, b> B\n")
        self.assertEqual((code, out), (2, ""))
        self.assertEqual(err, f"<stdin>:1:4: error: unknown relation 'q'; {UNKNOWN}\n")

    def test_missing_file_and_directory(self):
        missing = os.path.join(self.tmp, "missing.ara")
        for extra in ([], ["--json"]):
            for path, why in [(missing, "No such file or directory"), (self.tmp, "it is a directory")]:
                code, out, err = run("check", *extra, path)
                self.assertEqual((code, err), (2, f"ara: cannot read {path}: {why}\n"))
                if extra:
                    self.assertEqual(json.loads(out), {"errors": [
                        {"file": path, "line": None, "column": None, "message": f"cannot read {path}: {why}"}]})
                else:
                    self.assertEqual(out, "")

    def test_usage_errors(self):
        for args, why in [
            ([], "no command given"),
            (["check"], "no file given"),
            (["check", "--json"], "no file given"),
            (["frobnicate", EXAMPLE], "unknown command frobnicate"),
            (["check", "--bogus", EXAMPLE], "unknown option --bogus"),
            (["check", EXAMPLE, EXAMPLE], "unexpected argument " + EXAMPLE),
            (["check", EXAMPLE, "--method"], "unknown option --method"),  # solve's option, not check's
            (["solve", EXAMPLE, "--method"], "option --method needs a value"),
        ]:
            code, out, err = run(*args)
            # With --json, the usage error is also the contract's JSON (issue 13).
            self.assertEqual((code, out), (2, "" if "--json" not in args else json.dumps(
                {"errors": [{"file": None, "line": None, "column": None, "message": why}]}) + "\n"), args)
            self.assertTrue(err.startswith(f"ara: {why}\n"), (args, err))
            # The usage of the command that failed, or of ara.
            usage = (f"Usage: ara {args[0]} [OPTIONS] FILE" if args[:1] in (["check"], ["solve"])
                     else "Usage: ara [OPTIONS] SUBCOMMAND")
            self.assertIn(usage, err, args)
        code, out, err = run("--help")
        self.assertEqual((code, err), (0, ""))
        self.assertIn("check FILE", out)


class Malformed(Case):
    """Every error as FILE:LINE:COLUMN: error: MESSAGE, exit 2, nothing on stdout."""

    def test_each_kind_of_error(self):
        cases = [
            ("A <x, b> B", f"1:4: error: unknown relation 'x'; {UNKNOWN}"),
            ("A <b[1,2][3,4], b> B", "1:5: error: relation b takes 1 bound, found 2"),
            ("A <m[1,2], b> B", "1:5: error: relation m takes no bounds, found 1"),
            ("A <{b,m}[1,2], b> B",
             "1:9: error: bounds on the disjunction {b,m} are not allowed; bounds go on a single atomic relation"),
            ("A apart[-1] B", "1:9: error: the gap of apart must be a number, at least 0, found '-1'"),
            ("A <b[15,10], b> B", "1:6: error: lower bound 15 is above upper bound 10"),
            ("A <b[NaN,10], b> B", "1:6: error: expected a number, found 'NaN': NaN is not a bound"),
            ("A <b[0,1e400], b> B", "1:8: error: 1e400 is out of range: numbers are at most 1e9 in magnitude"),
            ("A <b[0,1e-7], b> B",
             "1:8: error: 1e-7 has more than 6 decimal places, the resolution of coordinates"),
            ("A <b[10,15", "1:11: error: expected ']' or ')' after 15, found end of line"),
            ("A <b[5), b> B", "1:7: error: expected ',' after 5, found ')'"),
            ("A <b, b>", "1:9: error: expected an object name after the relation, found end of line"),
            ("A <b, b> B\0", "1:11: error: unexpected control byte 0x00"),
            (b"A <b, b> B\xff\xfe", "1:11: error: invalid UTF-8 byte 0xff"),
            ("A <b> B", "1:3: error: expected 2 axis relations (the network has 2 dimensions), found 1"),
            ("A Size[1,2]", "1:3: error: Size takes 2 ranges in 2 dimensions, found 1"),
            ("A At[1,2][1,2][1,2]", "1:3: error: At takes 4 ranges in 2 dimensions, found 3"),
            ("dimensions 3\nA Size[1,2][1,2]", "2:3: error: Size takes 3 ranges in 3 dimensions, found 2"),
            ("dimensions 1\nA At[1,2][1,2][1,2]", "2:3: error: At takes 2 ranges in 1 dimension, found 3"),
            ("A fixed\ndimensions 3", "2:1: error: 'dimensions' must be the first statement"),
        ]
        for i, (text, error) in enumerate(cases):
            with self.subTest(text=text):
                self.assert_bad_input(text, error, modes=[["--json"]] if i % 2 else [[]])

    def test_every_error_in_order_and_nothing_half_read(self):
        with open(os.path.join(DATA, "malformed.ara"), "rb") as f:
            content = f.read()
        self.assert_bad_input(
            content,
            f"4:8: error: unknown relation 'x'; {UNKNOWN}",
            "5:9: error: relation b takes 1 bound, found 2",
            "6:13: error: bounds on the disjunction {b,m} are not allowed; bounds go on a single atomic relation",
            "7:13: error: bounds on the disjunction {b,o} are not allowed; bounds go on a single atomic relation",
            "8:12: error: lower bound 7 is above upper bound 4",
            "9:12: error: expected a number, found 'nan': NaN is not a bound",
            "10:12: error: 1e400 is out of range: numbers are at most 1e9 in magnitude",
            "11:12: error: 0.0000001 has more than 6 decimal places, the resolution of coordinates",
            "12:20: error: expected ']' or ')' after 7, found end of line",
            "13:7: error: expected 2 axis relations (the network has 2 dimensions), found 3",
            "14:7: error: At takes 4 ranges in 2 dimensions, found 2",
            "15:1: error: 'dimensions' must be the first statement",
        )
        # One bad line spoils an otherwise inconsistent example: exit 2, not 1.
        with open(EXAMPLE, "rb") as f:
            example = f.read()
        last = example.count(b"\n") + 1
        self.assert_bad_input(example + b"Cup <b, b> Plate Spoon\n",
                              f"{last}:18: error: expected end of line, found 'Spoon'")

    def test_binary_junk(self):
        rng = random.Random(2013)
        for case in range(6):
            junk = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 4000)))
            if case % 3 == 0:
                junk = b"A <b, b> B\n" + junk.replace(b"\n", b"") + b"\n"
            path = self.write(f"junk{case}.ara", junk)
            for extra in ([["--json"]] if case % 2 else [[]]):
                code, out, err = run("check", *extra, path)
                self.assertEqual((code, out if not extra else ""), (2, ""), case)
                errors = err.splitlines()
                self.assertTrue(errors)
                for e in errors:
                    self.assertRegex(e, "^" + re.escape(path) + r":\d+:\d+: error: \S")
                if extra:
                    self.assertEqual(json.loads(out), {"errors": [
                        error_json(path, e[len(path) + 1:]) for e in errors]})
                self.assertNotIn("\0", err)
        code, out, err = run("check", "-", stdin=b"\x7fELF\x02\x01\x01\0\0\0")
        self.assertEqual((code, out, err), (2, "", "<stdin>:1:1: error: unexpected control byte 0x7f\n"))

    def test_hostile_lines(self):
        # Long lines, deep nesting, huge exponents: quick errors, cut in messages.
        self.assert_bad_input("A <" + "{" * 200000 + ", b> B",
                              "1:5: error: expected a relation (one of b, bi, m, mi, o, oi, s, si, d, di, f, fi, eq), "
                              "found '{'")
        self.assert_bad_input("A <b[0," + "9" * 300000 + "], b> B",
                              "1:8: error: 99999999999999999999999999999999...(300000 characters) is out of range: "
                              "numbers are at most 1e9 in magnitude")
        self.assert_bad_input("A <b[0,1e99999999999999999999999999], b> B",
                              "1:8: error: 1e99999999999999999999999999 is out of range: numbers are at most 1e9 "
                              "in magnitude")
        long_name = "N" * 100000
        code, out, _ = run("check", "--json", self.write("long.ara", f"{long_name} <b, b> B\n"))
        self.assertEqual(code, 0)
        self.assertEqual(list(json.loads(out)["objects"]), [long_name, "B"])


def main():
    global ARA
    parser = argparse.ArgumentParser()
    parser.add_argument("--ara", required=True, help="the ara executable to test")
    args, rest = parser.parse_known_args()
    ARA = os.path.abspath(args.ara)
    unittest.main(argv=[sys.argv[0]] + rest)



class Conflicts(Case):
    """Every disjoint conflict with its amount, and --conflicts K."""

    SCENE = ("dimensions 1\nobjects Bowl, Plate, A, B\nBowl At[50,50][60,60]\n"
             "Plate At[40,40][50,50]\nBowl <bi[6,inf)> Plate\nA At[0,0][2,2]\nA Size[3,4]\n"
             "B At[10,10][12,12]\nB Size[3,4]\n")

    def test_every_conflict_with_its_amount(self):
        path = self.write("three.ara", self.SCENE)
        code, out, _ = run("check", path)
        self.assertEqual(code, 1)
        self.assertIn("By how much: Bowl.x- must be at least 56; it is observed at 50: 6 short.\n", out)
        self.assertIn("Conflict 2 of 3, disjoint from the ones above:\n", out)
        self.assertIn("By how much: A.x- must be at most -1; it is observed at 0: 1 over.\n", out)
        self.assertTrue(out.endswith("3 disjoint conflicts found.\n"), out)
        j = self.check_json(path, 1)
        self.assertEqual([c["amount"] for c in j["conflicts"]], [6, 1, 1])
        self.assertEqual([c["axis"] for c in j["conflicts"]], ["x", "x", "x"])
        # The first is the conflict the Network reports; the rest in the order found.
        lines = [[e["line"] for e in c["constraints"]] for c in j["conflicts"]]
        self.assertEqual(lines[0], [3, 4, 5])
        self.assertEqual(sorted(lines[1:]), [[6, 7], [8, 9]])
        self.assertEqual(j["conflicts"][0]["blamed"], {"line": 3, "column": 1, "shortfall": 6})

    def test_the_cap(self):
        path = self.write("three.ara", self.SCENE)
        code, out, _ = run("check", "--conflicts", "2", path)
        self.assertEqual(code, 1)
        self.assertTrue(out.endswith("2 disjoint conflicts found (at most 2 asked).\n"), out)
        code, out, _ = run("check", "--conflicts", "1", "--json", path)
        self.assertEqual(len(json.loads(out)["conflicts"]), 1)
        for bad in ("0", "1.5", "x"):
            code, out, err = run("check", "--conflicts", bad, path)
            self.assertEqual((code, out), (2, ""))
            self.assertIn(f"ara: invalid --conflicts {bad}: expected a whole number, at least 1\n", err)


if __name__ == "__main__":
    main()
