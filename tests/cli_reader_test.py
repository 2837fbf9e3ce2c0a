#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The reader end to end, through `ara check`, against the format contract
(docs/ara-format.md, "Limits", "Names", "Errors"): read errors with their
reason, every limit refused at its line and column in bounded time and memory
(on inputs generated here and streamed, never stored), the `objects` and `axis`
statements, and exit codes with names that warn.

    /usr/bin/python3 tests/cli_reader_test.py --ara build/ara
"""

import argparse
import fcntl
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest

ARA = "ara"  # set from --ara

UNKNOWN = "expected one of b, bi, m, mi, o, oi, s, si, d, di, f, fi, eq, a set {...} or *"
LINE_LIMIT = 1 << 20
FILE_LIMIT = 1 << 32
F_SETPIPE_SZ = 1031  # Linux: a larger pipe makes the streamed inputs quick
MB = 1024  # ru_maxrss is in kilobytes


class Outcome:
    """How a run of ara ended: exit status, outputs as text, seconds, peak memory (KB)."""

    def __init__(self, status, out, err, seconds, max_kb):
        self.status, self.out, self.err, self.seconds, self.max_kb = status, out, err, seconds, max_kb

    def __repr__(self):
        return f"exit {self.status}, {self.seconds:.2f} s, {self.max_kb} KB, stderr {self.err[:300]!r}"


def run(args, chunks=(), stdin=subprocess.PIPE, preexec_fn=None, timeout=60):
    """Runs ara with `chunks` (bytes, one after another) written to its standard
    input, however early it stops reading; kills it after `timeout` seconds."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        start = time.monotonic()
        p = subprocess.Popen([ARA, *args], stdin=stdin, stdout=out, stderr=err, preexec_fn=preexec_fn)
        watchdog = threading.Timer(timeout, p.kill)
        watchdog.start()
        try:
            if p.stdin is not None:
                try:
                    fcntl.fcntl(p.stdin.fileno(), F_SETPIPE_SZ, 1 << 20)
                except OSError:
                    pass
                try:
                    for chunk in chunks:
                        p.stdin.write(chunk)
                    p.stdin.close()
                except BrokenPipeError:  # ara stopped reading: the point of most tests here
                    pass
            _, status, usage = os.wait4(p.pid, 0)
        finally:
            watchdog.cancel()
        seconds = time.monotonic() - start
        p.returncode = os.waitstatus_to_exitcode(status)
        if p.stdin is not None:
            try:
                p.stdin.close()
            except BrokenPipeError:
                pass
        out.seek(0)
        err.seek(0)
        return Outcome(p.returncode, out.read().decode("utf-8"), err.read().decode("utf-8"), seconds,
                       usage.ru_maxrss)


def repeated(byte, count, then=b""):
    """`count` copies of `byte`, in chunks, then `then`."""
    chunk = byte * (1 << 22)
    for _ in range(count // len(chunk)):
        yield chunk
    yield byte * (count % len(chunk))
    yield then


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

    def check(self, content, *extra):
        """`ara check` on `content` as a file: (exit status, stdout, stderr, path)."""
        path = self.write("scene.ara", content)
        r = run(["check", *extra, path], stdin=subprocess.DEVNULL)
        return r.status, r.out, r.err, path

    def assert_refused(self, content, *errors):
        """`content` does not read: exit 2, nothing on stdout, exactly `errors`."""
        code, out, err, path = self.check(content)
        self.assertEqual((code, out), (2, ""), err)
        self.assertEqual(err, "".join(f"{path}:{e}\n" for e in errors))


class ReadErrors(Case):
    """A read error is an error with its reason, never an empty problem."""

    def test_closed_standard_input(self):
        r = run(["check", "-"], stdin=None, preexec_fn=lambda: os.close(0))
        self.assertEqual((r.status, r.out, r.err), (2, "", "ara: cannot read standard input: Bad file descriptor\n"))

    def test_a_directory_on_standard_input(self):
        fd = os.open(self.tmp, os.O_RDONLY)
        try:
            r = run(["check", "-"], stdin=fd)
        finally:
            os.close(fd)
        self.assertEqual((r.status, r.out, r.err), (2, "", "ara: cannot read standard input: Is a directory\n"))

    def test_standard_input_still_reads(self):
        r = run(["check", "--json", "-"], [b"objects B, A\n", b"A <b, b> B\n"])
        self.assertEqual((r.status, r.err), (0, ""))
        self.assertEqual(list(json.loads(r.out)["objects"]), ["B", "A"])


class Limits(Case):
    """Each limit refused at the first line (and column) past it, exit 2, in
    bounded time and memory; nothing after it is read."""

    def test_dev_zero_is_refused_within_a_second_and_100_mb(self):
        r = run(["check", "/dev/zero"], stdin=subprocess.DEVNULL, timeout=20)
        self.assertEqual((r.status, r.out), (2, ""), r)
        self.assertEqual(r.err, f"/dev/zero:1:{LINE_LIMIT + 1}: error: the line is longer than "
                                f"{LINE_LIMIT} bytes, the limit of a line\n")
        self.assertLess(r.seconds, 1.0, r)
        self.assertLess(r.max_kb, 100 * MB, r)

    def test_an_error_after_2_to_the_31_empty_lines_has_its_line(self):
        r = run(["check", "-"], repeated(b"\n", 1 << 31, b"A <x, b> B\n"), timeout=120)
        self.assertEqual((r.status, r.out), (2, ""), r)
        self.assertEqual(r.err, f"<stdin>:2147483649:4: error: unknown relation 'x'; {UNKNOWN}\n")
        self.assertLess(r.seconds, 20, r)
        self.assertLess(r.max_kb, 100 * MB, r)

    def test_a_line_of_2_to_the_31_spaces_is_refused_at_the_limit(self):
        r = run(["check", "-"], repeated(b" ", 1 << 31, b"x\n"), timeout=60)
        self.assertEqual((r.status, r.out), (2, ""), r)
        self.assertEqual(r.err, f"<stdin>:1:{LINE_LIMIT + 1}: error: the line is longer than {LINE_LIMIT} "
                                "bytes, the limit of a line\n")
        self.assertLess(r.seconds, 2, r)  # refused after a megabyte, not 2 GiB
        self.assertLess(r.max_kb, 100 * MB, r)

    def test_an_input_past_4_gib_is_refused_where_it_passes(self):
        r = run(["check", "-"], repeated(b"\n", FILE_LIMIT, b"A <b, b> B\n"), timeout=120)
        self.assertEqual((r.status, r.out), (2, ""), r)
        self.assertEqual(r.err, f"<stdin>:{FILE_LIMIT + 1}:1: error: the input is longer than {FILE_LIMIT} "
                                "bytes, the limit of a file\n")
        self.assertLess(r.max_kb, 100 * MB, r)
        # At the limit exactly, the input reads.
        r = run(["check", "--json", "-"], repeated(b"\n", FILE_LIMIT - 10, b"A <b, b> B"), timeout=120)
        line = FILE_LIMIT - 9
        once = "is used only once (a misspelt name makes a new object)"
        self.assertEqual((r.status, r.err), (0, f"<stdin>:{line}:1: warning: object 'A' {once}\n"
                                                f"<stdin>:{line}:10: warning: object 'B' {once}\n"), r)
        self.assertEqual(list(json.loads(r.out)["objects"]), ["A", "B"])

    def test_a_line_at_the_limit_reads(self):
        line = b"A <b, b> B" + b" " * (LINE_LIMIT - 10)
        code, out, _, _ = self.check(line + b"\nB <b, b> C\n")
        self.assertEqual(code, 0, out)
        self.assert_refused(b"\n" + line + b"  \nB <q, b> A\n",
                            f"2:{LINE_LIMIT + 1}: error: the line is longer than {LINE_LIMIT} bytes, the limit "
                            "of a line")

    def test_reading_stops_after_100_errors(self):
        content = "".join(f"A <q{i}, b> B\n" for i in range(150))
        self.assert_refused(content, *[f"{i + 1}:4: error: unknown relation 'q{i}'; {UNKNOWN}" for i in range(100)],
                            "101:4: error: more than 100 errors; the rest of the input is not read")


class ExactRange(Case):
    """The exact range of sums is a documented limit, refused at the line that passes it."""

    def test_the_line_past_the_exact_range_is_named(self):
        wide = "At" + "[-1000000000,1000000000]" * 4
        content = "".join(f"O{k} {wide}\n" for k in range(400))
        message = "error: the bounds of the network sum past the exact range (2^60 millionths)"
        code, out, err, path = self.check(content)
        self.assertEqual((code, out), (2, ""))
        self.assertEqual([l for l in err.splitlines() if ": error: " in l], [f"{path}:145:1: {message}"])
        code, out, err, path = self.check(content, "--json")
        self.assertEqual(code, 2)
        self.assertEqual(json.loads(out), {"errors": [{"file": path, "line": 145, "column": 1,
                                                       "message": message[len("error: "):]}]})
        # The same line 145 times is within the range: each pair of points counts once.
        code, out, err, path = self.check(f"O {wide}\n" * 145 + "O fixed\n")
        self.assertEqual(code, 0, err)


class Names(Case):
    """The `objects` statement, the `axis` statement, and warnings that keep the exit code."""

    def test_objects_declares_in_order(self):
        code, out, err, _ = self.check("objects Table, Cup  # the scene\n\nCup <d, d> Table\nCup Size[1,2][1,2]\n",
                                       "--json")
        self.assertEqual((code, err), (0, ""))
        self.assertEqual(list(json.loads(out)["objects"]), ["Table", "Cup"])

    def test_an_undeclared_name_is_an_error_at_its_place(self):
        self.assert_refused("objects Cup1, Cup2, Cup3\nCup1 <b, b> Cup2\nCup2 <b, b> cup3\nCup4 fixed\n",
                            "3:13: error: object 'cup3' is not declared in the objects statement at line 1",
                            "4:1: error: object 'Cup4' is not declared in the objects statement at line 1")
        self.assert_refused("objects A\nobjects B\nA <b, b> C\n",
                            "3:10: error: object 'C' is not declared in the objects statements at lines 1 to 2")

    def test_malformed_objects_statements(self):
        self.assert_refused("objects A, A\n", "1:12: error: object 'A' is already declared at line 1")
        self.assert_refused("objects A,\n", "1:11: error: expected an object name, found end of line")
        self.assert_refused("objects A B\n",
                            "1:11: error: expected ',' or end of line after an object name, found 'B'")
        self.assert_refused("A <b, b> B\nobjects A, B\n",
                            "2:1: error: 'objects' must come before the first constraint or 'fixed'")

    def test_an_object_called_objects_is_still_one(self):
        code, out, err, _ = self.check("objects fixed\nobjects <b, b> axis\naxis fixed\n", "--json")
        self.assertEqual((code, err), (0, ""))
        self.assertEqual(list(json.loads(out)["objects"]), ["objects", "axis"])

    def test_a_1d_file_may_name_its_axis(self):
        scene = "dimensions 1\n{}Talk At[10,10][12,12]\nTalk <m> Lunch\nLunch Size[1,1.5]\n"
        code, out, err, _ = self.check(scene.format("axis t  # time\n"), "--json")
        self.assertEqual((code, err), (0, ""))
        code2, out2, _, _ = self.check(scene.format(""), "--json")
        self.assertEqual(code2, 0)
        self.assertEqual(list(json.loads(out)["objects"]), list(json.loads(out2)["objects"]))
        self.assert_refused("axis t\nA <b, b> B\n",
                            "1:1: error: 'axis' names the axis of a 1-D network; this one has 2 dimensions "
                            "(write 'dimensions 1' first)")
        self.assert_refused("dimensions 1\naxis t\naxis u\n", "3:1: error: 'axis' is given twice (first at line 2)")
        self.assert_refused("dimensions 1\naxis t+\n",
                            "2:6: error: expected an axis name (a letter, then letters, digits or _), found 't+'")

    def test_warnings_keep_the_exit_code(self):
        # A name used once (`cup3`) and names that differ only in case are
        # warnings (tests/reader-test.cpp checks their words): the answer and
        # its exit code are those of the same scene without the slip. Whether
        # the command prints them is the command line's business.
        consistent = "Cup1 <b, b> Cup2\nCup2 <b, b> Cup3\nCup1 fixed\n{} fixed\n"
        slip = self.check(consistent.format("cup3"), "--json")
        fine = self.check(consistent.format("Cup3"), "--json")
        self.assertEqual((slip[0], fine[0]), (0, 0))
        self.assertEqual(list(json.loads(slip[1])["objects"]), ["Cup1", "Cup2", "Cup3", "cup3"])
        self.assertNotIn("error", slip[2])
        inconsistent = "Cup1 <b, b> Cup2\nCup2 <b, b> Cup1\nCup2 Size[1,2][1,2]\n{} fixed\n"
        slip = self.check(inconsistent.format("cup2"))
        fine = self.check(inconsistent.format("Cup2"))
        self.assertEqual((slip[0], fine[0]), (1, 1))
        self.assertNotIn("error", slip[2])

    def test_the_command_prints_warnings_and_strict_makes_them_errors(self):
        scene = "Cup1 <b, b> Cup2\nCup2 <b, b> Cup3\nCup1 fixed\ncup3 fixed\nCup2 fixed\n"
        once = "is used only once (a misspelt name makes a new object)"
        code, out, err, path = self.check(scene)
        self.assertEqual(code, 0)
        self.assertTrue(out.startswith(path + ": consistent"), out)
        expected = [f"{path}:2:13: warning: object 'Cup3' {once}",
                    f"{path}:4:1: warning: object 'cup3' differs only in case from 'Cup3' (line 2)"]
        self.assertEqual(sorted(err.splitlines()), sorted(expected))
        # --strict: the same words as errors, exit 2, and no answer.
        code, out, err, _ = self.check(scene, "--strict")
        self.assertEqual((code, out), (2, ""))
        self.assertEqual(sorted(err.splitlines()), sorted(e.replace("warning:", "error:") for e in expected))
        # With --json the errors are also the answer.
        code, out, err, _ = self.check(scene, "--strict", "--json")
        self.assertEqual(code, 2)
        self.assertEqual([e["line"] for e in json.loads(out)["errors"]], [2, 4])
        # A scene that declares its objects has no such warnings.
        code, out, err, _ = self.check("objects Cup1, Cup2, Cup3\n" + scene.replace("cup3", "Cup3"), "--strict")
        self.assertEqual((code, err), (0, ""))


def main():
    global ARA
    parser = argparse.ArgumentParser()
    parser.add_argument("--ara", required=True, help="the ara executable to test")
    args, rest = parser.parse_known_args()
    ARA = os.path.abspath(args.ara)
    unittest.main(argv=[sys.argv[0]] + rest)


if __name__ == "__main__":
    main()
