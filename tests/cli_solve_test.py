#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""End-to-end tests of `ara solve` and `ara describe` (docs/cli.md): exit codes,
JSON shapes, the inconsistent case reported as `ara check` reports it, and the
describe round trip through `ara check`."""
import re
import argparse
import json
import os
import subprocess
import sys
import tempfile
import unittest

ARA = None

KNOWLEDGE = """\
Fork  <d[5,inf)[5,inf), d[5,20][5,inf)> Table
Knife <d[5,inf)[5,inf), d[5,20][5,inf)> Table
Cup   <d[5,inf)[5,inf), d[5,20][5,inf)> Table
Fork  <b[10,15], di> Cup
Knife <bi[10,15], di> Cup
Fork  Size[4,8][18,24]
Knife Size[4,8][18,24]
Cup   Size[4,7][4,7]
fork   At[31,31][11,11][37,37][30,30]
table2 At[0,0][0,0][100,100][100,100]
table2 fixed
fork   <eq, eq> Fork
table2 <eq, eq> Table
knife  <eq, eq> Knife
"""
KNIFE_AT = "knife  At[40,40][10,10][46,46][29,29]\n"


# The reader's warnings (a name used once, names that differ only in case) are
# tested in cli_reader_test.py; the scenes here are small on purpose.
WARNING = re.compile(r"^.*:\d+:\d+: warning: .*\n", re.M)


def without_warnings(err):
    return WARNING.sub("", err)


def ara(*args, stdin=None):
    p = subprocess.run([ARA, *args], input=stdin, capture_output=True, text=True)
    return p.returncode, p.stdout, without_warnings(p.stderr)


class Files(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.dir.cleanup()

    def write(self, name, text):
        path = os.path.join(self.dir.name, name)
        with open(path, "w") as f:
            f.write(text)
        return path


class Solve(Files):
    def test_centred_json_places_the_cup(self):
        path = self.write("cup.ara", KNOWLEDGE)
        rc, out, err = ara("solve", path, "--json")
        self.assertEqual((rc, err), (0, ""))
        j = json.loads(out)
        self.assertEqual((j["consistent"], j["method"], j["exact"]), (True, "centered", True))
        # Issue 13: the same key order as `check` (x-, x+, y-, y+), in every command.
        self.assertEqual(list(j["placement"]["Cup"]), ["x-", "x+", "y-", "y+"])
        self.assertEqual(j["placement"]["Cup"], {"x-": 49.5, "y-": 16.25, "x+": 55, "y+": 21.75})
        self.assertEqual(j["placement"]["fork"], {"x-": 31, "y-": 11, "x+": 37, "y+": 30})
        self.assertEqual(j["notes"], [])

    def test_centred_text_shows_region_and_placement(self):
        rc, out, _ = ara("solve", "-", stdin=KNOWLEDGE)
        self.assertEqual(rc, 0)
        self.assertIn("-: consistent; centred placement (the paper's Section V) of 7 objects, 2-D:", out)
        self.assertIn("  Cup     lower corner x [47,52] y (11,20]  upper corner x [51,59] y (15,27]", out)
        self.assertIn("x- 49.5", out)

    def test_lower_is_not_exact_and_says_why(self):
        rc, out, _ = ara("solve", "-", "--method", "lower", "--json", stdin=KNOWLEDGE)
        self.assertEqual(rc, 0)
        j = json.loads(out)
        self.assertEqual((j["method"], j["exact"]), ("lower", False))
        self.assertIn("Cup.y- = 11 is the infimum of (11,20], not attainable", j["notes"])
        self.assertEqual(j["placement"]["Cup"]["x-"], 47)
        rc, out, _ = ara("solve", "-", "--method", "lower", stdin=KNOWLEDGE)
        self.assertIn("(NOT EXACT: see below)", out)
        self.assertIn("This placement is not exact", out)

    def test_upper(self):
        rc, out, _ = ara("solve", "-", "--method", "upper", "--json", stdin=KNOWLEDGE)
        j = json.loads(out)
        self.assertEqual((rc, j["method"]), (0, "upper"))
        self.assertEqual(j["placement"]["Cup"]["x+"], 59)

    def test_inconsistent_reports_the_conflict_as_check_does(self):
        path = self.write("scene.ara", KNOWLEDGE + KNIFE_AT)
        rc, out, _ = ara("solve", path, "--json")
        self.assertEqual(rc, 1)
        rc_check, check_out, _ = ara("check", path, "--json")
        self.assertEqual(rc_check, 1)
        # check adds every conflict with its amount after the first one.
        checked = json.loads(check_out)
        del checked["conflicts"]
        self.assertEqual(json.loads(out), checked)
        self.assertEqual(list(json.loads(out)), ["consistent", "dimensions", "conflict", "conflict_axis"])
        rc, text, _ = ara("solve", path)
        rc_check, check_text, _ = ara("check", path)
        self.assertEqual(rc, 1)
        self.assertTrue(check_text.startswith(text), check_text)
        self.assertTrue(check_text[len(text):].startswith("By how much: "), check_text)

    def test_bad_method_is_a_usage_error(self):
        rc, out, err = ara("solve", "-", "--method", "middle", stdin=KNOWLEDGE)
        self.assertEqual((rc, out), (2, ""))
        self.assertEqual(err, "ara: unknown method middle: expected centered, lower or upper\n")

    def test_parse_error_exits_2(self):
        rc, _, err = ara("solve", "-", stdin="A <b, x> B\n")
        self.assertEqual(rc, 2)
        self.assertTrue(err.startswith("<stdin>:1:7: error: unknown relation"), err)

    def test_three_dimensions_key_order(self):
        rc, out, _ = ara("solve", "-", "--json",
                         stdin="dimensions 3\nA At[0,0][0,0][0,0][1,1][2,2][3,3]\n")
        self.assertEqual(rc, 0)
        self.assertEqual(list(json.loads(out)["placement"]["A"].items()),
                         [("x-", 0), ("x+", 1), ("y-", 0), ("y+", 2), ("z-", 0), ("z+", 3)])


class Describe(Files):
    SCENE = ("a At[0,0][0,0][4,4][2,2]\n"
             "b At[4,4][1,1][6,6][2,2]\n"
             "c At[1,1][0,0][3,3][5,5]\n"
             "free Size[1,2][1,2]\n")

    def test_text_reads_back_consistent_with_the_ats(self):
        rc, out, _ = ara("describe", "-", stdin=self.SCENE)
        self.assertEqual(rc, 0)
        lines = [l for l in out.splitlines() if not l.startswith("#")]
        self.assertEqual(lines, ["a <m, fi> b", "a <di, s> c", "b <bi, d> c"])
        path = self.write("back.ara", out + self.SCENE)
        rc, check, _ = ara("check", path, "--json")
        self.assertEqual(rc, 0, check)
        self.assertTrue(json.loads(check)["consistent"])

    def test_json(self):
        rc, out, _ = ara("describe", "-", "--json", stdin=self.SCENE)
        self.assertEqual(rc, 0)
        j = json.loads(out)
        self.assertEqual(j["exact"], ["a", "b", "c"])
        self.assertEqual(j["dimensions"], 2)
        self.assertEqual(j["relations"][0], {"a": "a", "b": "b", "relation": "<m, fi>"})

    def test_one_dimension_starts_with_its_statement(self):
        rc, out, _ = ara("describe", "-", stdin="dimensions 1\na At[0,0][2,2]\nb At[1,1][3,3]\n")
        self.assertEqual(rc, 0)
        self.assertEqual(out.splitlines()[0], "dimensions 1")
        self.assertEqual(out.splitlines()[-1], "a <o> b")

    def test_paper_scene_propagated_objects(self):
        rc, out, _ = ara("describe", "-", stdin=KNOWLEDGE)
        self.assertEqual(rc, 0)
        self.assertIn("Fork <eq, eq> fork\n", out)
        self.assertNotIn("Cup", out)

    def test_inconsistent_exits_1(self):
        rc, out, _ = ara("describe", "-", "--json", stdin=KNOWLEDGE + KNIFE_AT)
        self.assertEqual(rc, 1)
        self.assertFalse(json.loads(out)["consistent"])


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--ara", required=True)
    args, rest = parser.parse_known_args()
    ARA = args.ara
    unittest.main(argv=[sys.argv[0]] + rest)
