#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""End-to-end tests of `ara render`: the SVG is read with a real XML parser and
checked for what it shows (one labelled shape per object, placements at the
solver's coordinates after the view transform, the culprit and its move, the
legend); the PNG is decoded and checked for size and colours at known places."""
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
    args, rest = parser.parse_known_args()
    ARA = args.ara
    unittest.main(argv=[sys.argv[0]] + rest)
