#!/usr/bin/env python3
"""The C++ examples of docs/library.md as programs, and their check.

`extract DOC OUTDIR` writes every ```cpp example=NAME block to OUTDIR/NAME.cpp
and the ```text output=NAME block that shows its output to OUTDIR/NAME.out,
and the names, one a line, to OUTDIR/examples.txt (CMake builds one program
each). `run PROGRAM EXPECTED` runs a built example and fails unless it exits 0
and prints exactly the expected text.
"""
import os
import re
import subprocess
import sys

BLOCK = re.compile(r"^```(cpp|text) (example|output)=([\w-]+)\n(.*?)^```\n", re.M | re.S)


def extract(doc, outdir):
    with open(doc, encoding="utf-8") as f:
        text = f.read()
    code, shown = {}, {}
    for lang, kind, name, body in BLOCK.findall(text):
        (code if kind == "example" else shown)[name] = body
    missing = sorted(set(code) ^ set(shown))
    if missing:
        sys.exit(f"{doc}: examples without output or output without example: {', '.join(missing)}")
    os.makedirs(outdir, exist_ok=True)

    def write(path, content):  # only when changed, so builds stay incremental
        try:
            with open(path, encoding="utf-8") as f:
                if f.read() == content:
                    return
        except FileNotFoundError:
            pass
        with open(path, "w", encoding="utf-8") as f:
            f.write(content)

    for name in code:
        write(os.path.join(outdir, name + ".cpp"), code[name])
        write(os.path.join(outdir, name + ".out"), shown[name])
    write(os.path.join(outdir, "examples.txt"), "".join(n + "\n" for n in code))


def run(program, expected):
    with open(expected, encoding="utf-8") as f:
        want = f.read()
    p = subprocess.run([program], capture_output=True, text=True, timeout=60)
    if p.returncode != 0 or p.stdout != want:
        sys.stdout.write(f"exit {p.returncode}\n--- expected\n{want}--- printed\n{p.stdout}{p.stderr}")
        return 1
    print("1 passed, 0 failed")
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "extract":
        extract(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 4 and sys.argv[1] == "run":
        sys.exit(run(sys.argv[2], sys.argv[3]))
    else:
        sys.exit(__doc__)
