"""`rsym view` in a real headless browser (Debian's chromium): the page's self-test
(view.html?selftest=1, docs/VIEWER.md) against the results file read with h5py, and a
screenshot that must show the mesh.

    /usr/bin/python3 tests/tools/test_view.py RSYM_BINARY CHROMIUM WORK_DIR

Exits 0 when every check holds, 1 with the failed check otherwise.
"""

import base64
import html
import json
import math
import os
import re
import struct
import subprocess
import sys
import zlib

import h5py
import numpy as np

rsym, chromium, work = sys.argv[1], sys.argv[2], sys.argv[3]
WIDTH, HEIGHT, PANEL = 900, 600, 280  # window size; the control panel's width (engine/view_page.html)


def fail(message):
    sys.exit(f"test_view: FAIL: {message}")


def check(condition, message):
    if not condition:
        fail(message)


def run(*arguments):
    done = subprocess.run([rsym, *arguments], capture_output=True, text=True)
    check(done.returncode == 0, f"rsym {' '.join(arguments)}: exit {done.returncode}\n{done.stderr}")
    return done.stdout


def browser(url, *arguments):
    # No network at all (every host name fails to resolve): the page must need nothing else.
    command = [chromium, "--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
               "--no-first-run", "--no-default-browser-check", "--host-resolver-rules=MAP * ~NOTFOUND",
               f"--user-data-dir={work}/profile", f"--window-size={WIDTH},{HEIGHT}", *arguments, url]
    done = subprocess.run(command, capture_output=True, text=True, timeout=180)
    check(done.returncode == 0, f"chromium exit {done.returncode}\n{done.stderr[-2000:]}")
    return done.stdout


def png_pixels(path):
    """(width, height, rows of RGB(A) bytes) of an 8-bit RGB or RGBA PNG, non-interlaced."""
    data = open(path, "rb").read()
    check(data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG")
    at, idat, header = 8, b"", None
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    width, height, depth, colour, _, _, interlace = header
    check(depth == 8 and colour in (2, 6) and interlace == 0, f"{path}: unsupported PNG type {header}")
    channels = 3 if colour == 2 else 4
    raw, stride = zlib.decompress(idat), width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up, corner = previous[i], previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
        rows.append(line)
        previous = line
    return width, height, channels, rows


results, page = os.path.join(work, "cube.h5"), os.path.join(work, "view.html")
# Spacing 0.4 r: fewer samples (944) than vertices (5,048), so vertices take their nearest
# sample's colour, and some r-disks hold fewer than 10 samples (NaN eigenvalues, never <= T);
# the cube still has pairs, maps and an SFE.
run("detect", "builtin:cube", "-o", results, "--max-grown-samples", "20000", "--spacing-fraction", "0.4", "-q")
summary = run("view", results, "-o", page)
check(os.path.exists(page) and not [n for n in os.listdir(work) if n.startswith("view.html.tmp")],
      "view.html not written (or a temporary left)")
text = open(page, encoding="utf-8").read()
print(f"test_view: {summary.strip()} ({os.path.getsize(page)} bytes)")

# Self-contained: nothing is fetched (no URL, no external script, style or image).
for pattern in (r"https?://", r"<script[^>]+src", r"<link", r"url\(", r"@import"):
    check(not re.search(pattern, text), f"view.html refers to something outside it ({pattern})")


def embedded(name, dtype):
    match = re.search(name + r': "([A-Za-z0-9+/=]*)"', text)
    check(match, f"view.html has no {name} array")
    return np.frombuffer(base64.b64decode(match.group(1)), dtype=dtype)


with h5py.File(results, "r") as f:
    vertices, faces = f["/mesh/vertices"][:], f["/mesh/faces"][:]
    sample_vertex = f["/samples/vertex"][:]
    mu = f["/slippage/eigenvalues"][:, :3]
    stored_classes = f["/slippage/slippability"][:]
    stored_threshold = float(f["/slippage"].attrs["threshold"])
    embedding = f["/sfe/embedding"][:]
    pairs = np.column_stack([f["/discrete/pairs/" + name][:].astype(np.int64) for name in ("sample", "image", "map")])
    num_maps = f["/discrete/maps/source_sample"].shape[0]

check(np.isnan(mu).any(), "no NaN eigenvalues: their classification goes untested")

# The arrays in the page are the file's.
check(np.array_equal(embedded("vertices", "<f4"), vertices.astype(np.float32).ravel()), "vertices differ")
check(np.array_equal(embedded("faces", "<u4"), faces.ravel()), "faces differ")
check(np.array_equal(embedded("sampleVertex", "<i4"), sample_vertex), "sample vertices differ")
check(np.array_equal(embedded("eigenvalues", "<f8"), mu.ravel(), equal_nan=True), "eigenvalues differ")
check(np.array_equal(embedded("embedding", "<f8"), embedding.ravel()), "embedding differs")
vertex_sample = embedded("vertexSample", "<i4")
num_samples = len(sample_vertex)
check(len(vertex_sample) == len(vertices) and vertex_sample.min() >= -1 and vertex_sample.max() < num_samples,
      "vertexSample out of range")
check(np.array_equal(vertex_sample[sample_vertex], np.arange(num_samples)), "a sample's vertex is not its own")
check(num_samples < len(vertices), "every vertex is a sample: the spread to vertices goes untested")

dom = browser("file://" + page + "?selftest=1", "--dump-dom")
match = re.search(r'<pre id="selftest">(.*?)</pre>', dom, re.S)
check(match and match.group(1), "the self-test wrote no result (the page did not run)")
result = json.loads(html.unescape(match.group(1)))
check(result["errors"] == [], f"JavaScript errors: {result['errors']}")
check("<title>selftest: done</title>" in dom, "the self-test did not finish")


def vertex_counts(sample_class, num_classes):
    counts = [0] * num_classes
    for s in vertex_sample:
        if s >= 0:
            counts[sample_class[s]] += 1
    return counts


# Slider: the stored threshold first (the file's classes), then each moved position.
steps = result["thresholds"]
check(steps[0]["threshold"] == stored_threshold, f"starts at {steps[0]['threshold']}, not {stored_threshold}")
check(steps[0]["vertex_counts"] == vertex_counts(stored_classes, 4), "classes at the stored threshold differ")
for step in steps:
    classes = np.sum(mu <= step["threshold"], axis=1)  # NaN <= T is False
    expected = vertex_counts(classes, 4)
    check(step["vertex_counts"] == expected, f"T={step['threshold']}: counts {step['vertex_counts']}, expected {expected}")
    print(f"test_view: T={step['threshold']:.3g}: vertices per class {expected}")
check(len({tuple(s["vertex_counts"]) for s in steps}) >= 3, "moving the slider did not change the classes")

# Click: SFE distance from the picked vertex's sample; its images marked.
click = result["click"]
check(click["vertex"] >= 0 and click["mode"] == "sfe", f"the click picked nothing or did not switch to SFE: {click}")
sample = int(vertex_sample[click["vertex"]])
check(click["sample"] == sample, "the picked vertex's sample differs")
images = sorted({int(b) for a, b in pairs[:, :2] if a == sample and b != sample})
check(click["images"] == images, f"images {click['images']}, expected {images}")
distance = []
for s in range(num_samples):  # the page's order of operations, so the doubles agree exactly
    total = 0.0
    for j in range(embedding.shape[1]):
        d = float(embedding[s, j]) - float(embedding[sample, j])
        total += d * d
    distance.append(math.sqrt(total))
maximum = sorted(distance)[(num_samples - 1) // 2]
check(click["sfe_maximum"] == maximum, f"SFE colour bar ends at {click['sfe_maximum']}, expected {maximum}")


def distance_colour(t):  # engine/vertex_fields.cpp, with the page's rounding (half up)
    stops = [(30, 60, 220), (40, 200, 230), (50, 190, 60), (240, 220, 40), (220, 30, 30)]
    if not t > 0:
        return stops[0]
    if t >= 1:
        return stops[4]
    position = t * 4
    segment = min(3, int(math.floor(position)))
    u = min(1.0, max(0.0, position - segment))
    a, b = stops[segment], stops[segment + 1]
    return tuple(min(255, max(0, math.floor((1 - u) * a[k] + u * b[k] + 0.5))) for k in range(3))


expected = [c for s in vertex_sample for c in (distance_colour(distance[s] / maximum) if s >= 0 else (128, 128, 128))]
wrong = sum(1 for v in range(len(vertices)) if click["colours"][3 * v:3 * v + 3] != expected[3 * v:3 * v + 3])
check(wrong == 0, f"SFE colours differ from the distances at {wrong} vertices")
zero = sum(1 for s in vertex_sample if s >= 0 and distance[s] == 0)
check(click["changed_vertices"] > len(vertices) // 2, f"the click changed only {click['changed_vertices']} colours")
print(f"test_view: click on vertex {click['vertex']}: {len(images)} images, {zero} at distance 0, "
      f"colour bar to {maximum:.4g}")

# Map selector: the last map's sources and images.
chosen = result["map"]
check(chosen["map"] == num_maps - 1 and chosen["mode"] == "map", f"map selection: {chosen}")
role = np.zeros(num_samples, dtype=np.int64)
of_map = pairs[pairs[:, 2] == num_maps - 1]
role[of_map[:, 0]] |= 1
role[of_map[:, 1]] |= 2
check(chosen["vertex_counts"] == vertex_counts(role, 4), f"map colours {chosen['vertex_counts']} differ")

# Screenshot of the page as it opens: the mesh in slippability colours right of the panel.
shot = os.path.join(work, "view.png")
browser("file://" + page, f"--screenshot={shot}")
width, height, channels, rows = png_pixels(shot)
drawn = blue = total = 0
for y in range(height):
    row = rows[y]
    for x in range(PANEL + 10, width):
        r, g, b = row[channels * x:channels * x + 3]
        total += 1
        drawn += (r, g, b) != (255, 255, 255)
        blue += b > r + 60 and b > g + 60
print(f"test_view: screenshot {width}x{height}: {drawn} of {total} pixels drawn, {blue} blue (3-slippable)")
check(drawn > total // 10, "the screenshot shows no mesh")
check(blue > total // 20, "the screenshot shows no 3-slippable (blue) faces")
print("test_view: ok")
