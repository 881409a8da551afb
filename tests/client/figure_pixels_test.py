#!/usr/bin/python3
"""The CLI's figures, made by the real CLI against a real server, checked as SVG and as pixels.

Usage: figure_pixels_test.py GEODESIC_CLI GEODESIC_SERVER [unittest args]

For every figure in FIGURES:
  - it parses as XML (xml.etree) with the expected root data-figure;
  - elements counted by selector (e.g. "polyline.arm[data-pose]") match the expected counts;
  - every coordinate (points, animated point lists, x/y/cx/cy/x1.., rectangles, circles) lies
    inside the viewBox: nothing lies outside the canvas;
  - headless Chromium renders it (a PNG of the viewBox's size, not blank), and for each layer
    (e.g. the arm, the curves) a copy without that layer's elements renders differently, with
    every changed pixel inside the layer's own bounding box: the layer is drawn, where it says.
  - animations: the SMIL clock moves the arm (a later frame differs from the first).

Add a figure with one Figure(...) entry. Needs Debian's chromium and python3-pil (.ci/deps.sh
installs both); without chromium the pixel part is skipped (exit code 77, CTest's SKIP) after the
SVG checks ran.
"""
import copy
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_e2e_test import Server  # noqa: E402  (the same server start-up as the e2e tests)

CLI = SERVER = None
SVG_NS = "http://www.w3.org/2000/svg"
NS = "{%s}" % SVG_NS
SKIP = 77
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@dataclass
class Layer:
    """Elements matched by `selector` form a layer that must show at least `min_pixels` pixels."""
    name: str
    selector: str
    min_pixels: int = 200


@dataclass
class Figure:
    name: str
    args: list          # CLI arguments; "{out}" is replaced by the figure's path
    figure: str         # the root's data-figure
    counts: dict        # selector -> expected number of elements
    layers: list = field(default_factory=list)
    animated: bool = False


FIGURES = [
    Figure("shoot_2r_case_a", ["shoot", "--example", "a", "--plot", "{out}"], "trajectory",
           {"polyline.curve": 7, "polyline.arm[data-pose]": 8},
           [Layer("arm", "polyline.arm"), Layer("curves", "polyline.curve")]),
    Figure("solve_3r_case_c", ["solve", "--example", "c", "--plot", "{out}"], "trajectory",
           {"polyline.curve": 9, "polyline.arm[data-pose]": 8},
           [Layer("arm", "polyline.arm"), Layer("curves", "polyline.curve")]),
    Figure("shoot_ur5e", ["shoot", "--robot", "ur5e", "--metric", "pose", "--rho", "0.5",
                          "--q0", "0.3,-1.2,1.5,-1,1.2,0.4", "--qd0", "0.2,-0.1,0.15,0.1,-0.2,0.3",
                          "--plot", "{out}"], "trajectory",
           # 6 angles, 6 rates, speed, geodesic and baseline in two views; 8 poses in two views.
           {"polyline.curve": 17, "polyline.arm[data-pose]": 16},
           [Layer("arm", "polyline.arm"), Layer("curves", "polyline.curve")]),
    Figure("animate_2r_case_a", ["shoot", "--example", "a", "--animate", "{out}"], "animation",
           {"polyline.arm[data-pose=moving]": 1, "text.time[data-frame]": 101,
            "polyline.curve[data-series=ee]": 1, "script": 0},
           [Layer("arm", "polyline.arm"), Layer("trace", "polyline.curve"),
            Layer("time readout", "text.time", 50)], animated=True),
    Figure("animate_ur5e_solve", ["solve", "--robot", "ur5e", "--metric", "kinetic",
                                  "--q0", "0,-1.2,1.5,-1,1.2,0", "--q1", "0.5,-1,1.2,-0.8,1.4,0.3",
                                  "--nodes", "24", "--animate", "{out}"], "animation",
           {"polyline.arm[data-pose=moving]": 2, "text.time[data-frame]": 101, "script": 0},
           [Layer("arm", "polyline.arm"), Layer("trace", "polyline.curve")], animated=True),
    # Another figure joins with one entry, e.g. the surface (`geodesic metric --surface`):
    # Figure("surface_2r_kinetic", ["metric", "--robot", "planar2r", "--metric", "kinetic",
    #                               "--surface", "{out}"], "surface",
    #        {"polyline.curve": 1}, [Layer("surface", "path"), Layer("geodesic", "polyline.curve")]),
]

SELECTOR = re.compile(r"^(?P<tag>[a-zA-Z]*)(?:\.(?P<cls>[\w-]+))?"
                      r"(?:\[(?P<attr>[\w-]+)(?:=(?P<value>[^\]]+))?\])?$")


def select(root, selector):
    """Elements matching "tag.class[attr=value]" (each part optional)."""
    m = SELECTOR.match(selector)
    assert m, selector
    out = []
    for e in root.iter():
        tag = e.tag.replace(NS, "")
        if m["tag"] and tag != m["tag"]:
            continue
        if m["cls"] and m["cls"] not in (e.get("class") or "").split():
            continue
        if m["attr"] and (e.get(m["attr"]) is None or
                          (m["value"] is not None and e.get(m["attr"]) != m["value"])):
            continue
        out.append(e)
    return out


def numbers(text):
    return [float(v) for v in re.findall(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?", text)]


def element_points(e):
    """The (x, y) points an element places on the canvas, in user units (percentages skipped)."""
    tag = e.tag.replace(NS, "")
    pts = []
    if tag in ("polyline", "polygon"):
        v = numbers(e.get("points", ""))
        pts += list(zip(v[0::2], v[1::2]))
    if tag == "path" and re.fullmatch(r"[MLCQZ\d\s.,eE+-]*", e.get("d", "")):
        v = numbers(e.get("d", ""))  # absolute commands with coordinate pairs only
        pts += list(zip(v[0::2], v[1::2]))
    for child in e:
        if child.tag == NS + "animate" and child.get("attributeName") == "points":
            v = numbers(child.get("values", ""))
            pts += list(zip(v[0::2], v[1::2]))
    def num(name):
        value = e.get(name)
        return None if value is None or value.endswith("%") else float(value)
    if tag in ("text", "rect") and num("x") is not None:
        x, y = num("x"), num("y")
        pts.append((x, y))
        if tag == "rect":
            pts.append((x + num("width"), y + num("height")))
    if tag == "circle" and num("cx") is not None:
        cx, cy, r = num("cx"), num("cy"), num("r") or 0.0
        pts += [(cx - r, cy - r), (cx + r, cy + r)]
    if tag == "line":
        pts += [(num("x1"), num("y1")), (num("x2"), num("y2"))]
    return pts


def canvas_elements(root):
    """Elements drawn on the canvas (not inside <defs>, whose coordinates are marker-local)."""
    out = []
    def walk(e):
        if e.tag == NS + "defs":
            return
        out.append(e)
        for c in e:
            walk(c)
    walk(root)
    return out


def screenshot(svg_path, png_path, width, height, virtual_ms=None):
    """Renders svg_path in headless Chromium at its own size; returns the PIL image."""
    from PIL import Image
    with tempfile.TemporaryDirectory(prefix="chromium_profile_") as profile:
        cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               "--no-first-run", "--user-data-dir=" + profile, "--force-device-scale-factor=1",
               "--window-size=%d,%d" % (width, height), "--screenshot=" + png_path]
        if virtual_ms is not None:
            cmd.append("--virtual-time-budget=%d" % virtual_ms)
        cmd.append("file://" + os.path.abspath(svg_path))
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if r.returncode != 0 or not os.path.exists(png_path):
        raise AssertionError("chromium failed (%d): %s" % (r.returncode, r.stderr[-2000:]))
    with Image.open(png_path) as image:
        return image.convert("RGB")


def changed_pixels(a, b):
    """Coordinates of the pixels that differ between two equally sized RGB images."""
    from PIL import ImageChops
    diff = ImageChops.difference(a, b).convert("L").point(lambda v: 255 if v > 8 else 0)
    width = diff.size[0]
    return [(i % width, i // width) for i, v in enumerate(diff.getdata()) if v]


def without(tree, selector):
    """A copy of the SVG tree with the elements matching selector removed."""
    tree = copy.deepcopy(tree)
    root = tree.getroot()
    doomed = set(map(id, select(root, selector)))
    for parent in root.iter():
        for child in list(parent):
            if id(child) in doomed:
                parent.remove(child)
    return tree


def without_animation(tree):
    """A copy showing the first frame only (no SMIL), so that two renders are comparable."""
    tree = copy.deepcopy(tree)
    for parent in tree.getroot().iter():
        for child in list(parent):
            if child.tag in (NS + "animate", NS + "set", NS + "animateTransform"):
                parent.remove(child)
    return tree


class Figures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ET.register_namespace("", SVG_NS)
        cls.server = Server()
        cls.dir = tempfile.TemporaryDirectory(prefix="figures_")

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()
        cls.dir.cleanup()

    def make(self, fig):
        path = os.path.join(self.dir.name, fig.name + ".svg")
        if not os.path.exists(path):
            args = [a.replace("{out}", path) for a in fig.args]
            r = subprocess.run([CLI] + args + ["--server", self.server.address],
                               capture_output=True, text=True, timeout=300)
            self.assertEqual(r.returncode, 0, "%s\n%s\n%s" % (args, r.stdout[-2000:],
                                                              r.stderr[-2000:]))
        return path

    def test_svg_structure_and_canvas(self):
        for fig in FIGURES:
            with self.subTest(figure=fig.name):
                root = ET.parse(self.make(fig)).getroot()  # raises on invalid XML
                self.assertEqual(root.tag, NS + "svg")
                self.assertEqual(root.get("data-figure"), fig.figure)
                for selector, n in fig.counts.items():
                    self.assertEqual(len(select(root, selector)), n, selector)
                vx, vy, vw, vh = numbers(root.get("viewBox"))
                self.assertEqual((vw, vh), (float(root.get("width")), float(root.get("height"))))
                count = 0
                for e in canvas_elements(root):
                    for x, y in element_points(e):
                        count += 1
                        self.assertTrue(vx <= x <= vx + vw and vy <= y <= vy + vh,
                                        "%s at (%g, %g) outside the canvas %s in %s" %
                                        (e.tag, x, y, root.get("viewBox"), fig.name))
                self.assertGreater(count, 500)

    def test_unwritable_animation_path(self):
        r = subprocess.run([CLI, "shoot", "--example", "a", "--animate", "/nonexistent-dir/x.svg",
                            "--server", self.server.address], capture_output=True, text=True,
                           timeout=120)
        self.assertEqual(r.returncode, 6, r.stderr)
        self.assertIn("cannot write /nonexistent-dir/x.svg", r.stderr)

    @unittest.skipIf(CHROMIUM is None, "chromium is not installed")
    def test_pixels_in_chromium(self):
        for fig in FIGURES:
            with self.subTest(figure=fig.name):
                self.check_pixels(fig)

    def check_pixels(self, fig):
        path = self.make(fig)
        tree = ET.parse(path)
        root = tree.getroot()
        width, height = int(float(root.get("width"))), int(float(root.get("height")))
        base_tree = without_animation(tree) if fig.animated else tree
        stem = os.path.join(self.dir.name, fig.name)

        def render(t, tag, **kw):
            svg = "%s.%s.svg" % (stem, tag)
            t.write(svg, xml_declaration=True, encoding="UTF-8")
            return screenshot(svg, svg[:-4] + ".png", width, height, **kw)

        full = render(base_tree, "full")
        self.assertEqual(full.size, (width, height))
        white = sum(1 for p in full.getdata() if p == (255, 255, 255))
        self.assertLess(white, 0.97 * width * height, "%s renders (nearly) blank" % fig.name)
        for layer in fig.layers:
            pixels = changed_pixels(full, render(without(base_tree, layer.selector),
                                                 "no-" + layer.name.replace(" ", "-")))
            self.assertGreaterEqual(len(pixels), layer.min_pixels,
                                    "%s: the %s is not drawn" % (fig.name, layer.name))
            pts = [p for e in select(base_tree.getroot(), layer.selector)
                   for p in element_points(e)]
            x0 = min(p[0] for p in pts) - 10
            x1 = max(p[0] for p in pts) + 10
            y0 = min(p[1] for p in pts) - 10
            y1 = max(p[1] for p in pts) + 10
            if layer.selector.startswith("text"):  # text extends around its anchor
                x0, x1, y0 = x0 - 120, x1 + 120, y0 - 20
            stray = [p for p in pixels if not (x0 <= p[0] <= x1 and y0 <= p[1] <= y1)]
            self.assertEqual(stray[:5], [], "%s: %s pixels outside its box" % (fig.name,
                                                                                layer.name))
        if fig.animated:
            # The SMIL clock moves the arm: a later moment differs from the first frame.
            later = render(tree, "later", virtual_ms=1500)
            self.assertGreaterEqual(len(changed_pixels(full, later)), 100,
                                    "%s: the arm does not move" % fig.name)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    CLI, SERVER = sys.argv[1], sys.argv[2]
    import cli_e2e_test
    cli_e2e_test.CLI, cli_e2e_test.SERVER = CLI, SERVER
    program = unittest.main(argv=[sys.argv[0]] + sys.argv[3:], exit=False, verbosity=2)
    if not program.result.wasSuccessful():
        sys.exit(1)
    if CHROMIUM is None:
        print("SKIPPED: the pixel checks need Debian's chromium (apt-get install chromium; "
              ".ci/deps.sh installs it); the SVG checks ran and passed")
        sys.exit(SKIP)
