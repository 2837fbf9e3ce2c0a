#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# The include graph follows the layers of docs/design.md: every header of
# include/araplus is in the layer table (one row each), and none includes a
# header of a higher layer. Usage: include-graph-test.py SOURCE_DIR
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
design = (root / "docs" / "design.md").read_text()
section = design.split("## Layers", 1)[1].split("\n## ", 1)[0]

layer = {}  # header -> (number, name)
problems = []
for line in section.splitlines():
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) < 3 or not re.match(r"^\d+ ", cells[0]):
        continue
    number, name = cells[0].split(" ", 1)
    for header in re.findall(r"`([a-z_]+\.h)`", cells[1]):
        if header in layer:
            problems.append(f"{header} is listed twice in the layer table")
        layer[header] = (int(number), name)

headers = sorted(p.name for p in (root / "include" / "araplus").glob("*.h"))
for h in headers:
    if h not in layer:
        problems.append(f"{h} is not in the layer table of docs/design.md")
for h in sorted(layer):
    if h not in headers:
        problems.append(f"{h} is in the layer table but not in include/araplus")

include = re.compile(r'^\s*#\s*include\s+"araplus/([a-z_]+\.h)"', re.M)
for h in headers:
    if h not in layer:
        continue
    text = (root / "include" / "araplus" / h).read_text()
    for used in include.findall(text):
        if used not in layer:
            continue
        if layer[used][0] > layer[h][0]:
            problems.append(
                f"{h} (layer {layer[h][0]} {layer[h][1]}) includes {used} "
                f"(layer {layer[used][0]} {layer[used][1]}), a higher layer")

for p in problems:
    print(p)
if problems:
    sys.exit(1)
print(f"{len(headers)} headers in {len(set(layer.values()))} layers, no upward include")
