#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Every output the docs show is the program's: each fenced block that starts
with `$ ara ...` (or `$ cat FILE`) is run from the repository's root, standard
error with standard output, and must print exactly the lines under it, up to
the next `$` line. A JSON example preceded by `<!-- output of: ara ... -->` is
checked against that command's JSON: every key it shows, in the order shown,
with the value shown; `[...]` and `{...}` stand for any value, and a list that
ends in `...` may go on. Every example of docs/cookbook.md is shown there with
its picture.

    python3 tests/docs_test.py --ara build/ara            # check
    python3 tests/docs_test.py --ara build/ara --update   # rewrite the outputs
"""
import argparse
import difflib
import json
import os
import re
import shlex
import subprocess
import sys
import unittest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
DOCS = ["README.md", "docs/cli.md", "docs/recover.md", "docs/render.md", "docs/cookbook.md",
        "docs/ara-format.md"]
ARA = None
ANY = "\u2026"
MARK = re.compile(r"^<!-- output of: (.*) -->\s*$")


def run(command, errors=True):
    """The text a `$` line prints: `ara ARGS` through the binary, `cat FILE` as
    read; standard error too unless `errors` is false (JSON is standard output)."""
    words = shlex.split(command)
    if words[0] == "cat":
        return "".join(open(os.path.join(ROOT, w)).read() for w in words[1:])
    if words[0] != "ara":
        raise ValueError(f"the docs may only run ara or cat: {command}")
    p = subprocess.run([ARA] + words[1:], cwd=ROOT, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT if errors else subprocess.DEVNULL, text=True)
    return p.stdout


def blocks(lines):
    """(first, last) line indices of each fenced block's body, and the line before its fence."""
    out, i = [], 0
    while i < len(lines):
        if lines[i].startswith("```"):
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            out.append((i + 1, j, lines[i]))
            i = j
        i += 1
    return out


def transcripts(text):
    """Each command of a `$` block: (command, shown output, line range of the output)."""
    lines = text.split("\n")
    found = []
    for first, last, _ in blocks(lines):
        if first >= last or not lines[first].startswith("$ "):
            continue
        k = first
        while k < last:
            command = lines[k][2:]
            end = k + 1
            while end < last and not lines[end].startswith("$ "):
                end += 1
            found.append((command, "".join(l + "\n" for l in lines[k + 1:end]), (k + 1, end)))
            k = end
    return found


def update(path):
    lines = open(path).read().split("\n")
    for command, _, (a, b) in reversed(transcripts("\n".join(lines))):
        shown = run(command)
        lines[a:b] = shown[:-1].split("\n") if shown.endswith("\n") else shown.split("\n")
    open(path, "w").write("\n".join(lines))


def example_json(text):
    """The JSON of an example, `{...}`, `[...]` and `...` (outside strings) as ANY."""
    out, i, in_string = [], 0, False
    while i < len(text):
        c = text[i]
        if in_string:
            out.append(c)
            if c == "\\":
                out.append(text[i + 1])
                i += 1
            elif c == '"':
                in_string = False
        elif c == '"':
            in_string = True
            out.append(c)
        elif text.startswith(("{...}", "[...]"), i):
            out.append(json.dumps(ANY))
            i += 4
        elif text.startswith("...", i):
            out.append(json.dumps(ANY))
            i += 2
        else:
            out.append(c)
        i += 1
    return json.loads("".join(out))


def matches(shown, real, where="$"):
    """Why `shown` is not what `real` has, or None."""
    if shown == ANY:
        return None
    if isinstance(shown, dict):
        if not isinstance(real, dict):
            return f"{where}: expected an object, the program has {real!r}"
        keys = [k for k in real if k in shown]
        if set(shown) - set(real):
            return f"{where}: the program has no {sorted(set(shown) - set(real))}"
        if keys != list(shown):
            return f"{where}: keys in the order {list(shown)}, the program's are {keys}"
        for k in shown:
            why = matches(shown[k], real[k], f"{where}.{k}")
            if why:
                return why
        return None
    if isinstance(shown, list):
        more = bool(shown) and shown[-1] == ANY and len(shown) > 1
        items = shown[:-1] if more else shown
        if not isinstance(real, list) or (len(real) != len(items) if not more
                                          else len(real) < len(items)):
            return f"{where}: {len(items)} items{' or more' if more else ''}, the program has {real!r}"
        for k, item in enumerate(items):
            why = matches(item, real[k], f"{where}[{k}]")
            if why:
                return why
        return None
    if shown != real:
        return f"{where}: the docs say {shown!r}, the program {real!r}"
    return None


class Docs(unittest.TestCase):
    def check_transcripts(self, doc):
        for command, shown, (line, _) in transcripts(open(os.path.join(ROOT, doc)).read()):
            real = run(command)
            if real != shown:
                diff = "".join(difflib.unified_diff(shown.splitlines(True), real.splitlines(True),
                                                    "the docs", "the program"))
                self.fail(f"{doc}:{line}: `{command}` prints otherwise "
                          f"(python3 tests/docs_test.py --ara ARA --update):\n{diff}")

    def check_json(self, doc):
        lines = open(os.path.join(ROOT, doc)).read().split("\n")
        for first, last, fence in blocks(lines):
            mark = MARK.match(lines[first - 2]) if first >= 2 else None
            if fence.strip() != "```json" or not mark:
                continue
            real = json.loads(run(mark.group(1), errors=False))
            why = matches(example_json("\n".join(lines[first:last])), real)
            self.assertIsNone(why, f"{doc}:{first}: `{mark.group(1)}`: {why}")

    def test_cookbook_shows_every_example_and_its_picture(self):
        text = open(os.path.join(ROOT, "docs/cookbook.md")).read()
        shown = {c for c, _, _ in transcripts(text)}
        folder = os.path.join(ROOT, "examples", "cookbook")
        names = sorted(f[:-4] for f in os.listdir(folder) if f.endswith(".ara"))
        self.assertGreaterEqual(len(names), 9)
        for name in names:
            self.assertIn(f"cat examples/cookbook/{name}.ara", shown)
            self.assertIn(f"](cookbook/{name}.png)", text)
            self.assertTrue(os.path.exists(os.path.join(ROOT, "docs", "cookbook", name + ".png")))
            self.assertTrue(any(c.startswith("ara ") and f"examples/cookbook/{name}.ara" in c
                                for c in shown), name)

    def test_the_checker_sees_differences(self):
        # The comparison itself: a changed value, a missing key, a reordered key.
        real = {"a": 1, "b": [1, 2], "c": {"d": 2}}
        self.assertIsNone(matches(example_json('{"a": 1, "b": [...], "c": {...}}'), real))
        self.assertIsNone(matches(example_json('{"a": 1, "b": [1, ...]}'), real))
        self.assertEqual(example_json('{"s": "a {...} b", "t": [...]}'), {"s": "a {...} b", "t": ANY})
        self.assertIsNotNone(matches(example_json('{"a": 2}'), real))
        self.assertIsNotNone(matches(example_json('{"b": [1], "a": 1}'), real))
        self.assertIsNotNone(matches(example_json('{"b": [1]}'), real))
        self.assertIsNotNone(matches(example_json('{"e": 1}'), real))
        text = "```\n$ cat README.md\nnot the readme\n```\n"
        (command, shown, _), = transcripts(text)
        self.assertNotEqual(run(command), shown)


for doc in DOCS:
    name = re.sub(r"\W", "_", doc)
    setattr(Docs, f"test_outputs_of_{name}", lambda self, d=doc: self.check_transcripts(d))
    setattr(Docs, f"test_json_of_{name}", lambda self, d=doc: self.check_json(d))


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--ara", required=True)
    parser.add_argument("--update", action="store_true",
                        help="rewrite every documented output with the program's")
    args, rest = parser.parse_known_args()
    ARA = os.path.abspath(args.ara)
    if args.update:
        for doc in DOCS:
            update(os.path.join(ROOT, doc))
        sys.exit(0)
    unittest.main(argv=[sys.argv[0]] + rest)
