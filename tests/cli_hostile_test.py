#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Hostile scenes end to end, through `ara`: every command answers in bounded
time and memory, or refuses up front with the documented message and exit
code (docs/ara-format.md, "Limits" and "Exit status"). The scenes are
generated here. The time limits are guards against a hang, far above what the
commands take (bench/RESULTS.md records that), not measurements.

    /usr/bin/python3 tests/cli_hostile_test.py --ara build/ara
"""

import argparse
import json
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_reader_test  # noqa: E402  (its `run`: status, outputs, seconds, peak memory)

MB = 1024  # ru_maxrss is in kilobytes


def run(args, timeout=60):
    return cli_reader_test.run(args, stdin=None, timeout=timeout)


class Scene(unittest.TestCase):
    def write(self, lines):
        d = tempfile.mkdtemp()
        path = os.path.join(d, "scene.ara")
        with open(path, "w") as f:
            f.write("".join(line + "\n" for line in lines))
        return path


class LargeChecks(Scene):
    def test_a_chain_of_100000_objects_is_checked(self):
        n = 100000
        path = self.write(["dimensions 2", f"objects {', '.join(f'O{i}' for i in range(n))}"] +
                          [f"O{i} <b, b> O{i + 1}" for i in range(n - 1)] + ["O0 At[0,0][0,0][1,1][1,1]"])
        r = run(["check", path], timeout=60)
        self.assertEqual(r.status, 0, r)
        self.assertIn(f"consistent ({n} objects, {n} constraints, 2-D)", r.out)
        # Each object starts after the one before ends, by any gap: above O0's end.
        line = next(l for l in r.out.splitlines() if l.startswith("  O99999 "))
        self.assertIn("x- (1,inf)", line)
        self.assertLess(r.seconds, 30, r)
        self.assertLess(r.max_kb, 1000 * MB, r)

    def test_a_bounded_chain_is_checked(self):
        # Bounded gaps make every point one strongly connected component.
        n = 100000
        path = self.write(["dimensions 1", f"objects {', '.join(f'O{i}' for i in range(n))}"] +
                          [f"O{i} <b[1,2]> O{i + 1}" for i in range(n - 1)] +
                          ["O0 At[0,0][1,1]"] + [f"O{i} Size[1,1]" for i in range(n)])
        r = run(["check", "--json", path], timeout=60)
        self.assertEqual(r.status, 0, r)
        last = json.loads(r.out)["objects"][f"O{n - 1}"]["x-"]
        self.assertEqual(last, [2 * (n - 1), 3 * (n - 1)])
        self.assertLess(r.seconds, 30, r)

    def test_a_cycle_of_3000_objects_is_explained(self):
        n = 3000
        path = self.write(["dimensions 2", f"objects {', '.join(f'O{i}' for i in range(n))}"] +
                          [f"O{i} <b, *> O{(i + 1) % n}" for i in range(n)])
        r = run(["check", path], timeout=60)
        self.assertEqual(r.status, 1, r)
        self.assertIn(f"These {n} constraints cannot all hold at once (the contradiction is on the x axis):",
                      r.out)
        self.assertIn("By how much: O0.x- - O1.x- must be more than 0; line 3 allows less than 0: "
                      "more than 0 short.\n", r.out)
        self.assertLess(r.seconds, 20, r)
        # The same with one bound in the cycle: the conflict is the cycle with it.
        path = self.write(["dimensions 1", f"objects {', '.join(f'O{i}' for i in range(n))}"] +
                          [f"O{i} <b[1,inf)> O{i + 1}" for i in range(n - 1)] + [f"O0 <bi[0,{n}]> O{n - 1}"])
        r = run(["check", "--json", path], timeout=60)
        self.assertEqual(r.status, 1, r)
        j = json.loads(r.out)
        self.assertEqual(len(j["conflict"]), n)  # every gap and the bound that closes the cycle
        self.assertEqual((j["conflicts"][0]["amount"], j["conflicts"][0]["amount_strict"]), (n - 1, True))


class Recovery(Scene):
    def pairs(self, k, extra=0):
        """k pairs displaced independently (each pair too close for its rule), and
        `extra` observed objects that fit."""
        lines = ["dimensions 1"]
        for i in range(k):
            lines += [f"P{i} <b[5,inf)> Q{i}", f"P{i} At[{100 * i},{100 * i}][{100 * i + 1},{100 * i + 1}]",
                      f"Q{i} At[{100 * i + 2},{100 * i + 2}][{100 * i + 3},{100 * i + 3}]"]
        for i in range(extra):
            lines += [f"R{i} At[{100 * (k + i)},{100 * (k + i)}][{100 * (k + i) + 1},{100 * (k + i) + 1}]"]
        return self.write(lines)

    def test_thirty_independent_pairs_are_a_product(self):
        path = self.pairs(30)
        r = run(["recover", "--json", path], timeout=60)
        self.assertEqual(r.status, 0, r)
        j = json.loads(r.out)
        self.assertEqual(j["candidate_count"], str(2 ** 30))
        self.assertEqual((j["candidates"], j["chosen"]), ([], None))
        self.assertEqual(len(j["groups"]), 30)
        for i, g in enumerate(sorted(j["groups"], key=lambda g: int(g["objects"][0][1:]))):
            self.assertEqual(g["objects"], [f"P{i}", f"Q{i}"])
            self.assertEqual([c["remove"] for c in g["candidates"]], [[f"P{i}"], [f"Q{i}"]])
        self.assertEqual(len(j["culprits"]), 30)
        self.assertLess(r.seconds, 20, r)
        r = run(["recover", path], timeout=60)
        self.assertEqual(r.status, 0, r)
        self.assertIn(f"that restore consistency: {2 ** 30}, one set of each of\n30 independent groups", r.out)
        self.assertLess(len(r.out), 20000)

    def test_few_sets_are_listed_as_before(self):
        r = run(["recover", "--json", self.pairs(3, extra=2)])
        self.assertEqual(r.status, 0, r)
        j = json.loads(r.out)
        self.assertEqual(len(j["candidates"]), 8)
        self.assertEqual(j["candidate_count"], "8")
        self.assertEqual(j["candidates"][0]["remove"], ["P0", "P1", "P2"])
        self.assertEqual(len(j["groups"]), 3)

    def test_limits_stop_the_search_with_exit_3(self):
        path = self.pairs(30)
        r = run(["recover", "--max-candidates", "0", "--timeout", "1", path], timeout=60)
        self.assertEqual((r.status, r.out), (3, ""), r)
        self.assertEqual(r.err, "ara: the culprit search passed its time limit of 1 s "
                                "(see --max-candidates and --timeout)\n")
        self.assertLess(r.seconds, 15, r)
        # One group of 2 candidates, at most 1 listed.
        r = run(["recover", "--max-candidates", "1", "--json", self.pairs(1)])
        self.assertEqual((r.status, r.out[:1]), (3, "{"), r)
        self.assertEqual(json.loads(r.out)["errors"][0]["message"],
                         "one group of candidates has more than 1 culprit sets of the least size (1 object each) "
                         "(see --max-candidates and --timeout)")
        r = run(["recover", "--max-candidates", "x", self.pairs(1)])
        self.assertEqual((r.status, r.err), (2, "ara: invalid --max-candidates x: expected a whole number\n"))


    def test_a_placement_framed_beyond_1e9_is_checked(self):
        # The centred solution frames A's unbounded start below -1e9; checking the
        # placement must not re-read it as an `At` (whose bounds stop at 1e9).
        path = self.write(["dimensions 1", "objects A, B", "A At(-inf,inf)(-inf,-999999990]", "B At[5,5][3,3]"])
        for extra in ([], ["--json"]):
            r = run(["recover", path, *extra])
            self.assertEqual((r.status, r.err), (0, ""), r)
        j = json.loads(r.out)
        self.assertEqual((j["culprits"], j["placed_consistent"]), (["B"], True))
        self.assertLess(j["loose"]["A"]["x-"], -1e9)


class Dense(Scene):
    def test_10000_objects_are_refused_up_front_by_the_dense_commands(self):
        n = 10000
        path = self.write(["dimensions 2", f"objects {', '.join(f'O{i}' for i in range(n))}"] +
                          [f"O{i} <b, b> O{i + 1}" for i in range(n - 1)])
        # The recovery's rigidity needs all pairs: refused up front.
        for command, extra in (("recover", []), ("render", ["--recover", "-o", "-"])):
            r = run([command, path, *extra], timeout=60)
            self.assertEqual((r.status, r.out), (2, ""), (command, r))
            self.assertEqual(r.err, f"ara: {path}: {command} needs 12.8 GB of distance matrices for 10000 objects "
                                    "(at most 1 GiB, 2895 objects in 2-D); ara check answers scenes of any size\n")
            self.assertLess(r.max_kb, 500 * MB, r)
        # The check, the picture of the regions and the relations between exact
        # objects (none here) need no matrix: answered, in memory linear in the file.
        for command, extra in (("check", []), ("describe", []), ("render", ["-o", "-"])):
            r = run([command, path, *extra], timeout=60)
            self.assertEqual((r.status, r.err), (0, ""), (command, r))
            self.assertLess(r.max_kb, 1024 * MB, r)  # render: 66 MB in Release, 540 MB under ASan
        self.assertTrue(r.out.startswith("<?xml") or r.out.startswith("<svg"), r.out[:80])
        self.assertIn(">O9999<", r.out)
        # `solve` builds a matrix only where it is cheaper than the edges: on a
        # scene with 120 edges a point per axis (every object equal to O0, over
        # and over), past 1 GiB, it is refused.
        dense = self.write(["dimensions 2", f"objects {', '.join(f'O{i}' for i in range(3000))}"] +
                           [f"O0 <eq, eq> O{1 + k % 2999}" for k in range(180000)])
        r = run(["solve", dense], timeout=60)
        self.assertEqual((r.status, r.out), (2, ""), r)
        self.assertEqual(r.err, f"ara: {dense}: solve needs 1.2 GB of distance matrices for 3000 objects "
                                "(at most 1 GiB, 2895 objects in 2-D); ara check answers scenes of any size\n")
        # With a disjunction, the search closes each axis: refused up front too.
        with open(path, "a") as f:
            f.write("O0 apart O2\n")
        r = run(["check", path], timeout=60)
        self.assertEqual((r.status, r.out), (2, ""), r)
        self.assertEqual(r.err, f"ara: {path}: check with disjunctions needs 12.8 GB of distance matrices for "
                                "10000 objects (at most 1 GiB, 2895 objects in 2-D); without disjunctions, ara check "
                                "answers scenes of any size\n")

    def test_describe_is_refused_when_its_answer_passes_1_gib(self):
        # A line for each pair of exactly placed objects: 49,995,000 of them here,
        # refused before any is listed.
        n = 10000
        path = self.write([f"objects {', '.join(f'O{i}' for i in range(n))}"] +
                          [f"O{i} At[{i},{i}][0,0][{i + 1},{i + 1}][1,1]" for i in range(n)])
        message = (f"{path}: describe would list 49995000 pairs of 10000 exactly placed objects, {{}} GB "
                   "(at most 1 GiB); ara check gives the bounds of every object")
        r = run(["describe", path], timeout=60)
        self.assertEqual((r.status, r.out, r.err), (2, "", f"ara: {message.format('3.7')}\n"), r)
        self.assertLess(r.max_kb, 500 * MB, r)
        r = run(["describe", path, "--json"], timeout=60)  # JSON's keys take more
        self.assertEqual(r.status, 2, r)
        self.assertEqual(json.loads(r.out)["errors"][0]["message"], message.format("5.7"))

    def test_solve_answers_past_the_matrices_on_the_edges(self):
        # 10000 objects in pairs, each pair side by side: no matrix (12.8 GB), the
        # searches on the edges instead, in memory linear in the file.
        n = 10000
        path = self.write(["dimensions 2", f"objects {', '.join(f'O{i}' for i in range(n))}"] +
                          [f"O{i} <b, b> O{i + 1}" for i in range(0, n, 2)])
        r = run(["solve", path, "--json"], timeout=60)
        self.assertEqual(r.status, 0, r)
        j = json.loads(r.out)
        self.assertEqual(len(j["placement"]), n)
        for i in range(0, n, 2):
            a, b = j["placement"][f"O{i}"], j["placement"][f"O{i + 1}"]
            self.assertLess(a["x+"], b["x-"])
            self.assertLess(a["y+"], b["y-"])
        self.assertLess(r.max_kb, 1024 * MB, r)  # 27 MB in Release, 540 MB under ASan


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--ara", required=True)
    args, rest = parser.parse_known_args()
    cli_reader_test.ARA = os.path.abspath(args.ara)
    unittest.main(argv=[sys.argv[0], *rest])
