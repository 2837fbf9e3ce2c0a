#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""End-to-end tests of `ara render`: the SVG is read with a real XML parser and
checked for what it shows (one labelled shape per object, placements at the
solver's coordinates after the view transform, the culprit and its move, the
legend; labels that overlap nothing they must not and stay by their boxes, on
warehouse floors of 10, 50 and 200 pallets; what --objects, --crop, --size,
--slice and --labels change); the PNG is decoded and checked for size and
colours at known places."""
import random
import re
import argparse
import json
import os
import struct
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET
import zlib

ARA = None
WRITE_SCENE = None  # bench/write-scene, when the benchmarks are built
HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(HERE, "..", "examples", "table-setting.ara")
PLACE_CUP = os.path.join(HERE, "..", "examples", "place-cup.ara")
NS = {"svg": "http://www.w3.org/2000/svg"}


# The reader's warnings (a name used once, names that differ only in case) are
# tested in cli_reader_test.py; the scenes here are small on purpose.
WARNING = re.compile(r"^.*:\d+:\d+: warning: .*\n", re.M)


def without_warnings(err):
    return WARNING.sub("", err)


def ara(*args):
    p = subprocess.run([ARA, *args], capture_output=True, text=True)
    return p.returncode, p.stdout, without_warnings(p.stderr)


def names_of(path):
    """The object names of a scene, as `ara check --json` reports them."""
    _, out, _ = ara("check", "--json", path)
    j = json.loads(out)
    return set(j["objects"]) if j["consistent"] else None


def rects(root, cls):
    return [r for r in root.iter("{http://www.w3.org/2000/svg}rect")
            if cls in r.get("class", "").split()]


def view_transform(view):
    f = {k: float(view.get("data-" + k)) for k in ("scale", "left", "bottom", "x0", "y0")}
    return (lambda x: f["left"] + (x - f["x0"]) * f["scale"],
            lambda y: f["bottom"] - (y - f["y0"]) * f["scale"])


SVG = "{http://www.w3.org/2000/svg}"
BESIDE = 4  # pixels: a label this close to its box needs no leader line


def warehouse(n, seed=1, conflict=False):
    """A warehouse floor of n pallets in rows with aisles: most observed (At),
    every third one loose beside its row neighbour; with `conflict`, a rule the
    first two observations break."""
    rnd = random.Random(seed)
    cols = max(2, int((n * 1.6) ** 0.5))
    rows = (n + cols - 1) // cols
    width, height = cols * 14 + 10, rows * 18 + 10
    lines = ["objects Floor, " + ", ".join(f"P{k:03d}" for k in range(n)),
             f"Floor At[0,0][0,0][{width},{width}][{height},{height}]", "Floor fixed"]
    for k in range(n):
        r, c = divmod(k, cols)
        x, y = 5 + c * 14, 5 + r * 18
        w, h = rnd.choice([8, 10, 12]), rnd.choice([8, 10, 12])
        name = f"P{k:03d}"
        if k % 3 == 2 and c > 0:
            lines += [f"{name} <bi[1,3], {{s,d,f,eq,si,di,fi,o,oi}}> P{k - 1:03d}",
                      f"{name} <d, d> Floor", f"{name} Size[{w},{w}][{h},{h}]"]
        else:
            lines.append(f"{name} At[{x},{x}][{y},{y}][{x + w},{x + w}][{y + h},{y + h}]")
    if conflict:
        lines.append("P000 <bi[2,inf), *> P001")
    return "\n".join(lines) + "\n"


TWO_SHELVES = """# Two shelf boards: a plate on the bottom one, three cups on the top one.
dimensions 3
objects Bottom, Top, Plate, Cup1, Cup2, Cup3
Bottom At[0,0][0,0][0,0][100,100][30,30][2,2]
Bottom fixed
Top    At[0,0][0,0][40,40][100,100][30,30][42,42]
Top    fixed
Plate  At[10,10][2,2][2,2][60,60][28,28][4,4]
Cup1   At[20,20][5,5][42,42][28,28][13,13][52,52]
Cup2   At[40,40][5,5][42,42][48,48][13,13][52,52]
Cup3   At[60,60][5,5][42,42][68,68][13,13][52,52]
"""


def box(e):
    x, y = float(e.get("x")), float(e.get("y"))
    return (x, y, x + float(e.get("width")), y + float(e.get("height")))


def meets(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def gap(a, b):
    dx = max(0.0, b[0] - a[2], a[0] - b[2])
    dy = max(0.0, b[1] - a[3], a[1] - b[3])
    return (dx * dx + dy * dy) ** 0.5


def on(point, r, slack=0.6):
    x, y = point
    return r[0] - slack <= x <= r[2] + slack and r[1] - slack <= y <= r[3] + slack


def decode_png(path):
    """Width, height and a pixel accessor of an 8-bit RGB or RGBA PNG."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6)
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(height):
        kind, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return width, height, lambda x, y: tuple(rows[y][x * channels:x * channels + 3])


class Render(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.dir.cleanup()

    def render(self, *args, source=PLACE_CUP, expect=0):
        out = os.path.join(self.dir.name, "out.svg")
        rc, stdout, err = ara("render", source, "-o", out, *args)
        self.assertEqual((rc, err), (expect, ""))
        self.assertIn("wrote " + out, stdout)
        return out, ET.parse(out).getroot()

    def test_every_object_has_a_labelled_shape(self):
        _, root = self.render()
        shapes = {r.get("data-object") for r in root.iter("{http://www.w3.org/2000/svg}rect")
                  if r.get("data-object")}
        self.assertEqual(shapes, names_of(PLACE_CUP))
        for r in root.iter("{http://www.w3.org/2000/svg}rect"):
            if r.get("data-object"):
                self.assertEqual(r.find("svg:title", NS).text, r.get("data-object"))
        labels = " ".join(t.text for t in root.iter("{http://www.w3.org/2000/svg}text")
                          if t.get("class") == "label")
        for name in ("Cup", "Knife", "Fork = fork"):
            self.assertIn(name, labels)

    def test_placements_sit_where_the_solver_puts_them(self):
        _, root = self.render("--solve")
        _, out, _ = ara("solve", "--json", PLACE_CUP)
        placement = json.loads(out)["placement"]
        view = root.find("svg:g[@class='view']", NS)
        px, py = view_transform(view)
        placed = rects(root, "placement")
        # Every object not exactly known gets one: the cup, and the knife whose At
        # is dropped in this scene (knife and Knife are unified).
        self.assertEqual({r.get("data-object") for r in placed}, {"Cup", "Knife", "knife"})
        for r in placed:
            p = placement[r.get("data-object")]
            self.assertAlmostEqual(float(r.get("x")), px(p["x-"]), delta=0.01)
            self.assertAlmostEqual(float(r.get("width")), px(p["x+"]) - px(p["x-"]), delta=0.02)
            self.assertAlmostEqual(float(r.get("y")), py(p["y+"]), delta=0.01)
            self.assertAlmostEqual(float(r.get("height")), py(p["y-"]) - py(p["y+"]), delta=0.02)

    def test_regions_are_the_corner_bounds(self):
        _, root = self.render()
        _, out, _ = ara("check", "--json", PLACE_CUP)
        cup = json.loads(out)["objects"]["Cup"]
        px, py = view_transform(root.find("svg:g[@class='view']", NS))
        lower = [r for r in rects(root, "lower") if r.get("data-object") == "Cup"]
        self.assertEqual(len(lower), 1)
        self.assertAlmostEqual(float(lower[0].get("x")), px(cup["x-"][0]), delta=0.01)
        self.assertAlmostEqual(float(lower[0].get("width")), px(cup["x-"][1]) - px(cup["x-"][0]),
                               delta=0.02)
        self.assertAlmostEqual(float(lower[0].get("y")), py(cup["y-"][1]), delta=0.01)

    def test_recovery_marks_the_culprit_and_its_move(self):
        _, root = self.render("--recover", source=EXAMPLE)
        _, out, _ = ara("recover", "--json", EXAMPLE)
        rec = json.loads(out)
        self.assertEqual(rec["culprits"], ["knife"])
        moved = [r for r in rects(root, "culprit") if r.get("data-object") == "knife"]
        self.assertEqual(sorted(r.get("class") for r in moved), ["culprit from", "culprit to"])
        px, py = view_transform(root.find("svg:g[@class='view']", NS))
        to = next(r for r in moved if "to" in r.get("class").split())
        self.assertAlmostEqual(float(to.get("x")), px(rec["placement"]["knife"]["x-"]), delta=0.01)
        frm = next(r for r in moved if "from" in r.get("class").split())
        self.assertAlmostEqual(float(frm.get("x")), px(40), delta=0.01)  # knife At x- = 40
        self.assertEqual(len([l for l in root.iter("{http://www.w3.org/2000/svg}line")
                              if l.get("class") == "move"]), 1)
        legend = [t.text for t in root.iter("{http://www.w3.org/2000/svg}text")
                  if t.get("class") == "legend-line"]
        self.assertTrue(legend[0].startswith("Culprits: knife (least rigidity 0."), legend)
        self.assertIn("fork 0.", legend[1])
        self.assertIn("knife 0.", legend[1])

    def test_inconsistent_lists_the_conflict(self):
        _, root = self.render(source=EXAMPLE, expect=1)
        legend = [t.text for t in root.iter("{http://www.w3.org/2000/svg}text")
                  if t.get("class") == "legend-line"]
        self.assertEqual(legend[0], "These constraints cannot all hold at once:")
        self.assertIn("  line 23: fork   At[31,31][11,11][37,37][30,30]", legend)
        self.assertIn("  line 24: knife  At[40,40][10,10][46,46][29,29]", legend)
        highlighted = {r.get("data-object") for r in rects(root, "conflict")}
        self.assertEqual(highlighted, {"fork", "knife"})

    def legend(self, root):
        return [t.text for t in root.iter(SVG + "text") if t.get("class") == "legend-line"]

    def test_inconsistent_through_disjunctions_draws_the_recovery_scenario_and_the_conflict(self):
        tight = os.path.join(HERE, "data", "cups-apart-tight.ara")
        _, root = self.render(source=tight, expect=1)
        legend = self.legend(root)
        _, out, _ = ara("recover", "--json", tight)
        scenario = json.loads(out)["scenario"]
        first = legend.index("Scenario drawn, the one recovery is taken on (the disjunct chosen "
                             "for each disjunctive constraint):")
        self.assertEqual(legend[first + 1:first + 4],
                         [f"  line {s['line']}: {s['text']}, chosen {s['disjunct'] + 1} of 4: {s['relation']}"
                          for s in scenario])
        # The conflict is check's, through the disjunctions: lines 2 to 11.
        _, out, _ = ara("check", "--json", tight)
        conflict = json.loads(out)["conflict"]
        at = legend.index("These constraints cannot all hold at once:")
        self.assertEqual(legend[at + 1:at + 1 + len(conflict)],
                         [f"  line {c['line']}: {c['text']}" for c in conflict])
        self.assertEqual([c["line"] for c in conflict], list(range(2, 12)))
        # The exactly known object of the conflict is marked as in the convex case.
        self.assertEqual({r.get("data-object") for r in rects(root, "conflict")}, {"Tray"})
        self.assertEqual({r.get("data-object") for r in rects(root, "conflict-outline")}, {"Tray"})
        # The placement drawn by --recover keeps that scenario: the cups left to right.
        _, root = self.render("--recover", source=tight)
        self.assertIn(legend[first], self.legend(root))
        self.assertNotIn("These constraints cannot all hold at once:", self.legend(root))

    def test_a_disjunctive_picture_names_its_scenario_and_the_convex_conflict_stays(self):
        cups = os.path.join(HERE, "..", "examples", "cups-apart.ara")
        _, root = self.render("--solve", source=cups)
        legend = self.legend(root)
        self.assertEqual(legend[:4], [
            "Scenario drawn, the one found (the disjunct chosen for each disjunctive constraint):",
            "  line 9: Cup1 apart[2] Cup2, chosen 1 of 4: <b[2,inf), *>",
            "  line 10: Cup2 apart[2] Cup3, chosen 1 of 4: <b[2,inf), *>",
            "  line 11: Cup1 apart[2] Cup3, chosen 1 of 4: <b[2,inf), *>"])
        # The convex constraints alone in conflict: that conflict, as check names it.
        path = self.scene("A At[0,0][0,0][1,1][1,1]\nA Size[2,2][1,1]\nB At[5,5][0,0][6,6][1,1]\n"
                          "A apart B\n", "convex.ara")
        _, root = self.render(source=path, expect=1)
        legend = self.legend(root)
        at = legend.index("These constraints cannot all hold at once:")
        self.assertEqual(legend[at + 1:], ["  line 1: A At[0,0][0,0][1,1][1,1]",
                                           "  line 2: A Size[2,2][1,1]"])
        self.assertEqual({r.get("data-object") for r in rects(root, "conflict")}, {"A"})
        # Many disjunctions: the first 12 in the legend, then how many more.
        lines = ["dimensions 1"] + [f"O{i} At[{3 * i},{3 * i}][{3 * i + 1},{3 * i + 1}]" for i in range(6)]
        lines += [f"O{i} apart O{j}" for i in range(6) for j in range(i + 1, 6)]
        _, root = self.render(source=self.scene("\n".join(lines) + "\n", "many.ara"))
        legend = self.legend(root)
        self.assertEqual(len([l for l in legend if l.startswith("  line ")]), 12)
        self.assertIn("  and 3 more (ara check --json lists them)", legend)

    def test_three_dimensions_give_three_views(self):
        _, root = self.render(source=os.path.join(HERE, "data", "shelf-3d.ara"))
        views = [g.get("data-axes") for g in root.findall("svg:g[@class='view']", NS)]
        self.assertEqual(views, ["xy", "xz", "yz"])

    def test_one_dimension_gives_rows(self):
        _, root = self.render(source=os.path.join(HERE, "data", "lunch-1d.ara"))
        views = [g.get("data-axes") for g in root.findall("svg:g[@class='view']", NS)]
        self.assertEqual(views, ["x"])

    def test_png_has_the_size_and_the_colours(self):
        svg, root = self.render("--png", "--solve")
        png = svg[:-4] + ".png"
        width, height, pixel = decode_png(png)
        self.assertEqual((width, height), (int(root.get("width")), int(root.get("height"))))
        px, py = view_transform(root.find("svg:g[@class='view']", NS))
        _, out, _ = ara("solve", "--json", PLACE_CUP)
        cup = json.loads(out)["placement"]["Cup"]
        centre = (int(px((cup["x-"] + cup["x+"]) / 2)), int(py((cup["y-"] + cup["y+"]) / 2)))
        self.assertEqual(pixel(*centre), (0xa1, 0xd9, 0x9b))  # the placement's green
        self.assertEqual(pixel(int(px(20)), int(py(80))), (0xf0, 0xf0, 0xf0))  # the table
        self.assertEqual(pixel(2, 2), (255, 255, 255))  # the page

    def scene(self, text, name="scene.ara"):
        path = os.path.join(self.dir.name, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def check_labels(self, root):
        """No two labels meet; none covers the title, the legend or a conflict
        outline; each sits by its object's box or has a leader line to it.
        Returns how many objects are labelled."""
        title = next(t for t in root.iter(SVG + "text") if t.get("class") == "title")
        title_box = (float(title.get("x")), 0, float(title.get("x")) + 10.5 * len(title.text), 32)
        legend_top = min([float(t.get("y")) - 13 for t in root.iter(SVG + "text")
                          if t.get("class") == "legend-line"] + [1e9])
        key = root.find("svg:g[@class='legend']/svg:g[@class='key']", NS)
        key_top = min(float(r.get("y")) for r in key.iter(SVG + "rect"))
        labelled = 0
        for view in root.findall("svg:g[@class='view']", NS):
            frame = box(view.find("svg:rect[@class='frame']", NS))
            boxes = [(r.get("data-objects"), box(r)) for r in rects(view, "label-box")]
            texts = [t for t in view.iter(SVG + "text") if t.get("class") == "label"]
            self.assertEqual(len(texts), len(boxes))
            outlines = [box(r) for r in rects(view, "conflict-outline")]
            shapes = {}
            for r in view.iter(SVG + "rect"):
                if r.get("data-object") and "culprit from" != r.get("class"):
                    shapes.setdefault(r.get("data-object"), []).append(box(r))
            leaders = {}
            for l in view.iter(SVG + "line"):
                if l.get("class") == "leader":
                    leaders[l.get("data-objects")] = ((float(l.get("x1")), float(l.get("y1"))),
                                                      (float(l.get("x2")), float(l.get("y2"))))
            for k, (names, b) in enumerate(boxes):
                for other_names, other in boxes[k + 1:]:
                    self.assertFalse(meets(b, other), (names, other_names))
                self.assertFalse(meets(b, title_box), names)
                self.assertLess(b[3], min(key_top, legend_top), names)
                self.assertTrue(b[0] >= frame[0] and b[2] <= frame[2] and b[1] >= frame[1] and
                                b[3] <= frame[3], names)
                for o in outlines:
                    self.assertFalse(meets(b, o), names)
                for name in names.split():
                    near = min(gap(b, s) for s in shapes[name])
                    if near > BESIDE:
                        self.assertIn(names, leaders, f"{name}: {near} pixels away, no leader")
                        start, end = leaders[names]
                        self.assertTrue(any(on(start, s) for s in shapes[name]), name)
                        self.assertTrue(on(end, b), name)
                labelled += len(names.split())
        return labelled

    def test_labels_stay_clear_and_near_at_10_50_and_200_objects(self):
        for n in (10, 50, 200):
            for conflict in (False, True):
                with self.subTest(n=n, conflict=conflict):
                    text = warehouse(n, seed=n, conflict=conflict)
                    path = self.scene(text, f"w{n}.ara")
                    observed = set(re.findall(r"^(\w+) +At", text, re.M))
                    _, root = self.render(*([] if conflict else ["--solve"]), source=path,
                                          expect=1 if conflict else 0)
                    labelled = self.check_labels(root)
                    if conflict:
                        self.assertEqual({r.get("data-object") for r in
                                          rects(root, "conflict-outline")}, {"P000", "P001"})
                    # Every pallet and the floor: labelled, or named in the legend.
                    legend = " ".join(t.text for t in root.iter(SVG + "text")
                                      if t.get("class") == "legend-line")
                    dropped = re.search(r"Not labelled for lack of room \(hover for the name\): "
                                        r"(.*)", legend)
                    drawn = {r.get("data-object") for r in root.iter(SVG + "rect")
                             if r.get("data-object")}
                    # Without a consistent network the loose pallets have no region.
                    self.assertEqual(len(drawn), len(observed) if conflict else n + 1)
                    if labelled < len(drawn):
                        self.assertIsNotNone(dropped)
                    self.assertGreaterEqual(labelled, 0.9 * len(drawn))

    def test_labels_stay_clear_and_near_on_random_overlapping_scenes(self):
        # The random family of bench/generator.h: boxes overlap everywhere, so
        # labels must move away on leader lines, or be dropped.
        if not WRITE_SCENE:
            self.skipTest("needs --write-scene (the benchmarks' build)")
        for n, seed in ((10, 1), (50, 2), (200, 7)):
            with self.subTest(n=n):
                text = subprocess.run([WRITE_SCENE, str(n), str(seed)], capture_output=True,
                                      text=True, check=True).stdout
                _, root = self.render("--solve", source=self.scene(text, f"r{n}.ara"))
                labelled = self.check_labels(root)
                self.assertGreaterEqual(labelled, 0.9 * n)
                if n == 200:
                    self.assertTrue(any(l.get("class") == "leader" for l in root.iter(SVG + "line")))

    def test_the_canvas_grows_with_the_scene(self):
        _, small = self.render(source=self.scene(warehouse(10), "w10.ara"))
        _, large = self.render(source=self.scene(warehouse(200), "w200.ara"))
        self.assertGreater(float(large.get("width")), 1.8 * float(small.get("width")))

    def test_objects_draws_only_those(self):
        path = self.scene(warehouse(50), "w50.ara")
        _, root = self.render("--objects", "P003,P004,P040", source=path)
        drawn = {r.get("data-object") for r in root.iter(SVG + "rect") if r.get("data-object")}
        self.assertEqual(drawn, {"P003", "P004", "P040"})
        labels = {t.text for t in root.iter(SVG + "text") if t.get("class") == "label"}
        self.assertEqual(labels, {"P003", "P004", "P040"})
        # The frame is theirs: P003's box spans a good part of it.
        _, out, _ = ara("check", "--json", path)
        p3 = json.loads(out)["objects"]["P003"]
        view = root.find("svg:g[@class='view']", NS)
        px, _ = view_transform(view)
        r = next(r for r in rects(root, "object") if r.get("data-object") == "P003")
        self.assertAlmostEqual(float(r.get("x")), px(p3["x-"][0]), delta=0.01)
        self.assertLessEqual(float(view.get("data-x0")), p3["x-"][0])

    def test_crop_shows_exactly_that_part(self):
        path = self.scene(warehouse(50), "w50.ara")
        _, full = self.render(source=path)
        _, root = self.render("--crop", "0,0,40,40", source=path)
        view = root.find("svg:g[@class='view']", NS)
        self.assertEqual(float(view.get("data-x0")), 0)
        self.assertEqual(float(view.get("data-y0")), 0)
        frame = box(view.find("svg:rect[@class='frame']", NS))
        px, py = view_transform(view)
        self.assertAlmostEqual(frame[2], px(40), delta=0.01)
        self.assertAlmostEqual(frame[1], py(40), delta=0.01)
        _, out, _ = ara("check", "--json", path)
        objects = json.loads(out)["objects"]
        drawn = {r.get("data-object") for r in rects(root, "object")}
        for name, o in objects.items():
            if name == "Floor" or o["x-"][0] != o["x-"][1]:
                continue  # the loose ones have regions; the floor spans everything
            inside = o["x+"][0] <= 40 and o["y+"][0] <= 40
            outside = o["x-"][0] >= 40 or o["y-"][0] >= 40
            if inside:
                self.assertIn(name, drawn)
            if outside:
                self.assertNotIn(name, drawn)
        for r in root.iter(SVG + "rect"):
            if r.get("data-object"):
                b = box(r)
                self.assertTrue(b[0] >= frame[0] - 0.01 and b[2] <= frame[2] + 0.01 and
                                b[1] >= frame[1] - 0.01 and b[3] <= frame[3] + 0.01)
        self.assertLess(len(drawn), len({r.get("data-object") for r in rects(full, "object")}))

    def test_size_is_the_canvas(self):
        path = self.scene(warehouse(50), "w50.ara")
        svg, root = self.render("--size", "900x700", "--png", source=path)
        self.assertEqual((root.get("width"), root.get("height")), ("900", "700"))
        width, height, _ = decode_png(svg[:-4] + ".png")
        self.assertEqual((width, height), (900, 700))
        frame = box(root.find("svg:g[@class='view']/svg:rect[@class='frame']", NS))
        self.assertLessEqual(frame[2], 900)
        self.assertLessEqual(frame[3], 700 - 56)  # the key below it
        self.check_labels(root)
        rc, _, err = ara("render", path, "-o", svg, "--size", "100x100")
        self.assertEqual(rc, 2)
        self.assertIn("a canvas of 100x100 leaves no room for the picture", err)

    def test_slice_and_levels(self):
        path = self.scene(TWO_SHELVES, "shelves.ara")
        _, root = self.render(source=path)
        views = root.findall("svg:g[@class='view']", NS)
        self.assertEqual([v.get("data-axes") for v in views], ["xy", "xy", "xz", "yz"])

        def drawn(view):
            return {r.get("data-object") for r in view.iter(SVG + "rect") if r.get("data-object")}
        self.assertEqual(drawn(views[0]), {"Bottom", "Plate"})
        self.assertEqual(drawn(views[1]), {"Top", "Cup1", "Cup2", "Cup3"})
        self.assertEqual(drawn(views[3]), {"Bottom", "Top", "Plate", "Cup1", "Cup2", "Cup3"})
        # Each cup labelled by its own name, though they coincide from the side.
        side = sorted(t.text for t in views[3].iter(SVG + "text") if t.get("class") == "label")
        self.assertEqual(side, ["Bottom", "Cup1", "Cup2", "Cup3", "Plate", "Top"])
        self.check_labels(root)
        _, root = self.render("--slice", "z=40,60", source=path)
        views = root.findall("svg:g[@class='view']", NS)
        self.assertEqual([v.get("data-axes") for v in views], ["xy", "xz", "yz"])
        for v in views:
            self.assertEqual(drawn(v), {"Top", "Cup1", "Cup2", "Cup3"})
        rc, _, err = ara("render", PLACE_CUP, "-o", "-", "--slice", "z=0,1")
        self.assertEqual((rc, err), (2, "ara: render --slice: the scene is not 3-D\n"))

    def test_conflicts_are_drawn_above_everything(self):
        path = self.scene(TWO_SHELVES + "Cup2 <bi[30,inf), *, *> Cup1\n", "shelves.ara")
        _, root = self.render(source=path, expect=1)
        views = root.findall("svg:g[@class='view']", NS)
        for view in views:
            order = [r.get("class") for r in view.iter(SVG + "rect") if r.get("data-object")]
            outlines = [k for k, c in enumerate(order) if c == "conflict-outline"]
            self.assertEqual(outlines, list(range(len(order) - len(outlines), len(order))))
            names = {r.get("data-object") for r in rects(view, "conflict-outline")}
            # The cups are on the top level: not in the bottom level's view.
            self.assertEqual(names, set() if view is views[0] else {"Cup1", "Cup2"})
        self.check_labels(root)

    def test_one_dimension_names_its_axis_and_speaks_of_starts_and_ends(self):
        path = self.scene("dimensions 1\naxis t\nobjects A, B\nA At[0,0][2,2]\n"
                          "B <b[1,3]> A\nB Size[1,1]\n", "t.ara")
        _, root = self.render(source=path)
        self.assertEqual(root.find("svg:g[@class='view']", NS).get("data-axes"), "t")
        names = [t.text for t in root.iter(SVG + "text") if t.get("class") == "axis-name"]
        self.assertEqual(names, ["t"])
        key = " ".join(t.text for t in root.find("svg:g[@class='legend']", NS).iter(SVG + "text"))
        self.assertIn("start may go", key)
        self.assertIn("end may go", key)
        self.assertNotIn("corner", key)

    def test_labels_all_and_none(self):
        path = self.scene(warehouse(200, seed=3), "w200.ara")
        _, root = self.render("--labels", "none", source=path)
        self.assertEqual([t for t in root.iter(SVG + "text") if t.get("class") == "label"], [])
        _, root = self.render("--labels", "all", source=path)
        labelled = [n for r in rects(root, "label-box") for n in r.get("data-objects").split()]
        self.assertEqual(sorted(labelled), sorted(["Floor"] + [f"P{k:03d}" for k in range(200)]))
        legend = " ".join(t.text for t in root.iter(SVG + "text") if t.get("class") == "legend-line")
        self.assertNotIn("Not labelled", legend)

    def test_bad_view_options(self):
        out = os.path.join(self.dir.name, "x.svg")
        for args, message in [
                (["--labels", "some"], "render --labels: expected all, none or auto, got 'some'"),
                (["--size", "0x10"], "render --size: expected WxH in pixels (1 to 20000), got '0x10'"),
                (["--size", "800"], "render --size: expected WxH in pixels (1 to 20000), got '800'"),
                (["--crop", "1,2,3"],
                 "render --crop: expected 4 numbers separated by commas, got '1,2,3'"),
                (["--crop", "5,0,1,10"], "render --crop: expected x0 < x1 and y0 < y1, got '5,0,1,10'"),
                (["--objects", "Cup,Spoon"], "render --objects: no object named 'Spoon'")]:
            rc, stdout, err = ara("render", PLACE_CUP, "-o", out, *args)
            self.assertEqual((rc, stdout, err), (2, "", f"ara: {message}\n"), args)

    def test_bad_usage(self):
        rc, out, err = ara("render", PLACE_CUP)
        self.assertEqual((rc, out), (2, ""))
        self.assertEqual(err, "ara: render needs -o OUT.svg\n")
        rc, _, err = ara("render", PLACE_CUP, "-o", os.path.join(self.dir.name, "x.svg"),
                         "--solve", "--recover")
        self.assertEqual((rc, err), (2, "ara: render takes --solve or --recover, not both\n"))


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--ara", required=True)
    parser.add_argument("--write-scene")
    args, rest = parser.parse_known_args()
    ARA = args.ara
    WRITE_SCENE = args.write_scene
    unittest.main(argv=[sys.argv[0]] + rest)
