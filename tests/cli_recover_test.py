#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""End-to-end tests of `ara recover` against the format contract: JSON, text,
exit codes. Run by ctest as `cli_recover_test.py --ara PATH/TO/ara`."""

import re
import json
import os
import subprocess
import sys
import tempfile
import unittest

ARA = "ara"
HERE = os.path.dirname(os.path.abspath(__file__))
TABLE = os.path.join(HERE, "..", "examples", "table-setting.ara")


# The reader's warnings (a name used once, names that differ only in case) are
# tested in cli_reader_test.py; the scenes here are small on purpose.
WARNING = re.compile(r"^.*:\d+:\d+: warning: .*\n", re.M)


def without_warnings(err):
    return WARNING.sub("", err)


def run(*args, stdin=None):
    p = subprocess.run([ARA, "recover", *args], input=stdin, capture_output=True, text=True)
    return p.returncode, p.stdout, without_warnings(p.stderr)


class Scene:
    """A temporary .ara file."""

    def __init__(self, text):
        self.text = text

    def __enter__(self):
        fd, self.path = tempfile.mkstemp(suffix=".ara")
        with os.fdopen(fd, "w") as f:
            f.write(self.text)
        return self.path

    def __exit__(self, *exc):
        os.unlink(self.path)


class TableSetting(unittest.TestCase):
    def test_reference_rigidity_reproduces_the_authors_numbers(self):
        code, out, err = run(TABLE, "--json", "--rigidity", "reference", "--grid", "1")
        self.assertEqual(code, 0, err)
        r = json.loads(out)
        # The first contract's keys, then those added by issue 13.
        self.assertEqual(list(r), ["consistent", "dimensions", "culprits", "candidates", "placement",
                                   "conflict", "conflict_axis", "movable", "fixed", "chosen", "moves",
                                   "loose", "notes", "note_codes", "placed_consistent", "place", "displacement",
                                   "groups", "candidate_count"])
        self.assertIs(r["consistent"], False)
        self.assertEqual(r["culprits"], ["knife"])
        self.assertEqual([c["remove"] for c in r["candidates"]], [["fork"], ["knife"]])
        self.assertEqual(round(r["candidates"][0]["rigidity"], 6), 0.272078)
        self.assertEqual(round(r["candidates"][1]["rigidity"], 6), 0.271767)
        self.assertEqual(list(r["placement"]), ["knife"])
        self.assertEqual(list(r["placement"]["knife"]), ["x-", "x+", "y-", "y+"])

    def test_knife_in_every_mode(self):
        for extra in ([], ["--grid", "1"], ["--rigidity", "reference"],
                      ["--rigidity", "pairwise", "--grid", "0.5"]):
            with self.subTest(extra=extra):
                code, out, err = run(TABLE, "--json", *extra)
                self.assertEqual(code, 0, err)
                r = json.loads(out)
                self.assertEqual(r["culprits"], ["knife"])
                fork, knife = (c["rigidity"] for c in r["candidates"])
                self.assertLess(knife, fork)
                k = r["placement"]["knife"]
                # The knife keeps its size (Size[4,8][18,24]) and moves right.
                self.assertTrue(4 <= k["x+"] - k["x-"] <= 8)
                self.assertTrue(18 <= k["y+"] - k["y-"] <= 24)
                self.assertGreater(k["x-"], 40)

    def test_text_tells_the_story(self):
        code, out, err = run(TABLE, "--rigidity", "reference", "--grid", "1")
        self.assertEqual(code, 0, err)
        self.assertIn(": inconsistent.\n", out)
        self.assertIn("line 23: fork   At[31,31][11,11][37,37][30,30]", out)
        self.assertIn("line 24: knife  At[40,40][10,10][46,46][29,29]", out)
        self.assertIn("In short: the observations of fork and knife cannot both hold", out)
        self.assertIn("Observed objects that may be moved: fork and knife (table2 is fixed).", out)
        self.assertIn("  remove fork   rigidity 0.272078\n", out)
        self.assertIn("  remove knife  rigidity 0.271767   <- chosen\n", out)
        self.assertIn("Recovery: move knife by the least displacement, 21 (the largest shift of a "
                      "corner).\n", out)
        self.assertIn("  knife   observed at x [40,46], y [10,29]\n", out)
        self.assertIn("put it at   x [61,67], y [10,29]\n", out)
        self.assertIn("moved by    21 (x- +21, x+ +21, y- 0, y+ 0); size kept\n", out)
        self.assertIn("admissible: lower corner x- [", out)
        self.assertIn("  Cup     at x [", out)
        self.assertIn("with knife and Cup placed there, the scene is consistent.\n", out)

    def test_standard_input(self):
        with open(TABLE) as f:
            code, out, _ = run("-", "--json", stdin=f.read())
        self.assertEqual(code, 0)
        self.assertEqual(json.loads(out)["culprits"], ["knife"])


class Outcomes(unittest.TestCase):
    def test_consistent(self):
        with Scene("dimensions 1\nA At[0,0][2,2]\nB At[5,5][6,6]\nA <b> B\n") as path:
            code, out, _ = run(path, "--json")
            self.assertEqual(code, 0)
            self.assertEqual(json.loads(out), {"consistent": True, "dimensions": 1, "culprits": []})
            code, out, _ = run(path)
            self.assertEqual(code, 0)
            self.assertEqual(out, path + ": consistent as observed; nothing needs to move.\n")

    def test_no_recovery(self):
        text = "dimensions 1\nA At[0,0][2,2]\nB At[5,5][6,6]\nB fixed\nB Size[3,4]\n"
        with Scene(text) as path:
            code, out, _ = run(path, "--json")
            self.assertEqual(code, 1)
            self.assertEqual(json.loads(out), {
                "consistent": False, "dimensions": 1, "culprits": [], "candidates": [],
                "conflict": [{"line": 3, "column": 1, "text": "B At[5,5][6,6]",
                              "words": "B is observed to start at 5 and end at 6"},
                             {"line": 5, "column": 1, "text": "B Size[3,4]", "words": "B measures [3,4] along x"}],
                "conflict_axis": "x", "movable": ["A"], "fixed": ["B"]})
            code, out, _ = run(path)
            self.assertEqual(code, 1)
            self.assertIn("No recovery exists: even without the observations of the movable "
                          "objects (A), the rest conflicts.\n", out)

    def test_two_must_move(self):
        # b and d are each displaced from the chain a-b-c-d-e (gaps exactly 1).
        text = ("dimensions 1\n"
                "a <b[1,1]> b\nb <b[1,1]> c\nc <b[1,1]> d\nd <b[1,1]> e\n"
                "a At[0,0][1,1]\nb At[5,5][6,6]\nc At[4,4][5,5]\n"
                "d At[9,9][10,10]\ne At[8,8][9,9]\na fixed\nc fixed\ne fixed\n")
        with Scene(text) as path:
            code, out, _ = run(path, "--json")
            self.assertEqual(code, 0)
            r = json.loads(out)
            self.assertEqual(r["culprits"], ["b", "d"])
            self.assertEqual([c["remove"] for c in r["candidates"]], [["b", "d"]])
            self.assertEqual(r["placement"], {"b": {"x-": 2, "x+": 3}, "d": {"x-": 6, "x+": 7}})


class Errors(unittest.TestCase):
    def test_bad_rigidity(self):
        code, out, err = run(TABLE, "--rigidity", "rms")
        self.assertEqual((code, out), (2, ""))
        self.assertEqual(err, "ara: unknown rigidity 'rms': expected pairwise or reference\n")

    def test_bad_grid(self):
        code, _, err = run(TABLE, "--grid", "-1")
        self.assertEqual(code, 2)
        self.assertEqual(err, "ara: invalid --grid -1: the grid must not be negative\n")
        code, _, err = run(TABLE, "--grid", "one")
        self.assertEqual(code, 2)
        self.assertTrue(err.startswith("ara: invalid --grid one: "), err)

    def test_unreadable_file(self):
        with Scene("A At[0,0]\n") as path:
            code, out, err = run(path)
            self.assertEqual((code, out), (2, ""))
            self.assertTrue(err.startswith(path + ":1:"), err)


class Place(unittest.TestCase):
    """--place nearest (the default) and centred, in text and JSON alike."""

    def test_nearest_moves_the_knife_least_and_keeps_its_size(self):
        for extra in ([], ["--place", "nearest"]):
            code, out, _ = run(TABLE, "--json", *extra)
            self.assertEqual(code, 0)
            j = json.loads(out)
            self.assertEqual((j["place"], j["displacement"]), ("nearest", 21))
            move = j["moves"][0]
            self.assertEqual(move["to"], {"x-": 61, "x+": 67, "y-": 10, "y+": 29})
            self.assertEqual(move["shift"], {"x-": 21, "x+": 21, "y-": 0, "y+": 0})
            self.assertEqual((move["displacement"], move["size_kept"]), (21, True))
            self.assertEqual(move["observed"], {"x-": [40, 40], "x+": [46, 46], "y-": [10, 10], "y+": [29, 29]})
            self.assertEqual(j["placement"]["knife"], move["to"])

    def test_centred_is_the_papers_placement(self):
        for word in ("centred", "centered"):
            code, out, _ = run(TABLE, "--json", "--place", word)
            self.assertEqual(code, 0)
            j = json.loads(out)
            self.assertEqual(j["place"], "centred")
            move = j["moves"][0]
            self.assertEqual(move["to"], {"x-": 67.5, "x+": 73.5, "y-": 12.5, "y+": 33.5})
            self.assertEqual(move["displacement"], 27.5)
            self.assertIs(move["size_kept"], False)
        code, out, _ = run(TABLE, "--place", "centred")
        self.assertIn("Recovery: move knife to the centred solution (Section V).\n", out)
        self.assertIn("moved by    27.5 (x- +27.5, x+ +27.5, y- +2.5, y+ +4.5); size changed", out)

    def test_text_says_what_the_json_says(self):
        for place in ("nearest", "centred"):
            _, out, _ = run(TABLE, "--place", place)
            j = json.loads(run(TABLE, "--json", "--place", place)[1])
            for move in j["moves"]:
                shift = ", ".join(f"{k} {'+' if v > 0 else ''}{v:g}" for k, v in move["shift"].items())
                self.assertIn(f"moved by    {move['displacement']:g} ({shift})", out)
                to = move["to"]
                self.assertIn(f"put it at   x [{to['x-']:g},{to['x+']:g}], y [{to['y-']:g},{to['y+']:g}]", out)
            for name, b in j["loose"].items():
                self.assertIn(f"{name}     at x [{b['x-']:g},{b['x+']:g}], y [{b['y-']:g},{b['y+']:g}]", out)

    def test_one_dimension_says_start_or_end(self):
        text = "dimensions 1\nobjects A, B\nB At[0,0][4,4]\nB fixed\nA At[2,2][6,6]\nA <bi[1,2]> B\n"
        with Scene(text) as path:
            code, out, _ = run(path)
            self.assertEqual(code, 0)
            self.assertIn("Recovery: move A by the least displacement, 3 (the largest shift of a start or end).\n", out)
            self.assertIn("put it at   x [5,9]\n", out)

    def test_bad_place_is_an_error(self):
        code, out, err = run(TABLE, "--place", "middle")
        self.assertEqual((code, out), (2, ""))
        self.assertEqual(err, "ara: unknown placement 'middle': expected nearest or centred\n")


if __name__ == "__main__":
    if "--ara" in sys.argv:
        i = sys.argv.index("--ara")
        ARA = sys.argv[i + 1]
        del sys.argv[i:i + 2]
    unittest.main()
