#!/usr/bin/env python3
"""docs/images/polygon-mode.png: scenes/polygon-mode.json rendered with render.polygon_mode
"fill", {"front": "line", "back": "fill"} and "point", side by side (no dependencies: binary PPMs
from glint, a PNG written with zlib).  Usage: scripts/polygon_mode_picture.py BUILD/glint OUT.png"""
import json, os, struct, subprocess, sys, tempfile, zlib

glint, out = sys.argv[1], sys.argv[2]
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
scene = json.load(open(os.path.join(root, "scenes", "polygon-mode.json")))
panels = []
with tempfile.TemporaryDirectory() as tmp:
    for i, mode in enumerate(["fill", {"front": "line", "back": "fill"}, "point"]):
        scene["render"]["polygon_mode"] = mode
        path = os.path.join(tmp, f"{i}.json")
        json.dump(scene, open(path, "w"))
        ppm = os.path.join(tmp, f"{i}.ppm")
        subprocess.run([glint, "render", path, "-o", ppm, "-q"], check=True)
        data = open(ppm, "rb").read()
        # "P6 W H 255", one whitespace byte, then the pixels (no comments in glint's PPMs).
        header, pos = [], 0
        while len(header) < 4:
            while data[pos:pos + 1].isspace():
                pos += 1
            end = pos
            while not data[end:end + 1].isspace():
                end += 1
            header.append(data[pos:end])
            pos = end
        w, h = int(header[1]), int(header[2])
        panels.append((w, h, data[pos + 1:]))
w, h = panels[0][0], panels[0][1]
gap = 4
width = 3 * w + 2 * gap
rows = b""
for y in range(h):
    row = b"\x00"  # filter: none
    for k, (_, _, px) in enumerate(panels):
        row += px[3 * w * y: 3 * w * (y + 1)]
        if k < 2:
            row += b"\xff\xff\xff" * gap
    rows += row

def chunk(tag, body):
    return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)

png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, h, 8, 2, 0, 0, 0))
png += chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")
open(out, "wb").write(png)
