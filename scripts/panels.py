#!/usr/bin/env python3
"""A row of pictures of one scene that differ in one setting, joined side by side with a white gap
(the pictures in docs/images/ that compare modes). No dependencies: glint renders binary PPMs, the
PNG is written with zlib.

Usage: scripts/panels.py GLINT SCENE.json OUT.png KEY VALUE [VALUE ...]
  KEY    a dotted path into the scene JSON, e.g. render.polygon_mode or fog.mode
  VALUE  JSON, one per panel, e.g. '"fill"' '{"front": "line", "back": "fill"}'

The pictures in docs/images made with it:
  scripts/panels.py build/glint scenes/polygon-mode.json docs/images/polygon-mode.png \\
      render.polygon_mode '"fill"' '{"front": "line", "back": "fill"}' '"point"'
  scripts/panels.py build/glint scenes/normalize.json docs/images/normalize.png \\
      render.normalize '"always"' '"rescale"' '"off"'
  scripts/panels.py build/glint scenes/fog.json docs/images/fog.png \\
      fog '{"mode": "linear", "start": 4, "end": 22, "color": [0.55, 0.6, 0.68]}' \\
      '{"mode": "exp", "density": 0.09, "color": [0.55, 0.6, 0.68]}' \\
      '{"mode": "exp2", "density": 0.075, "color": [0.55, 0.6, 0.68]}'
  scripts/panels.py build/glint scenes/texture-filters.json docs/images/texture-filters.png \\
      materials.floor.texture.filter '"nearest"' '"linear"' '"linear_mipmap_linear"'
"""
import json, os, struct, subprocess, sys, tempfile, zlib

GAP = 4


def read_ppm(path):
    data = open(path, "rb").read()
    # "P6 W H 255", one whitespace byte, then the pixels (glint writes no comments).
    header, pos = [], 0
    while len(header) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        header.append(data[pos:end])
        pos = end
    if header[0] != b"P6" or header[3] != b"255":
        sys.exit(f"panels.py: {path} is not an 8-bit binary PPM")
    return int(header[1]), int(header[2]), data[pos + 1:]


def write_png(path, width, height, rows):
    def chunk(tag, body):
        return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")
    tmp = path + ".tmp"
    open(tmp, "wb").write(png)
    os.replace(tmp, path)  # atomically, as glint writes its images


def main():
    if len(sys.argv) < 6:
        sys.exit(__doc__)
    glint, scene_path, out, key = sys.argv[1:5]
    values = [json.loads(v) for v in sys.argv[5:]]
    scene = json.load(open(scene_path))
    # Relative model paths in the scene resolve against its directory: write the variants there.
    scene_dir = os.path.dirname(os.path.abspath(scene_path))
    panels = []
    with tempfile.TemporaryDirectory() as tmp:
        for i, value in enumerate(values):
            node = scene
            *parents, last = key.split(".")
            for name in parents:
                node = node.setdefault(name, {})
            node[last] = value
            variant = os.path.join(scene_dir, f".panels-{os.getpid()}-{i}.json")
            try:
                json.dump(scene, open(variant, "w"))
                ppm = os.path.join(tmp, f"{i}.ppm")
                subprocess.run([glint, "render", variant, "-o", ppm, "-q"], check=True)
            finally:
                os.remove(variant)
            panels.append(read_ppm(ppm))
    w, h = panels[0][0], panels[0][1]
    if any((pw, ph) != (w, h) for pw, ph, _ in panels):
        sys.exit("panels.py: the panels differ in size")
    rows = bytearray()
    for y in range(h):
        rows += b"\x00"  # PNG filter: none
        for k, (_, _, px) in enumerate(panels):
            rows += px[3 * w * y: 3 * w * (y + 1)]
            if k + 1 < len(panels):
                rows += b"\xff\xff\xff" * GAP
    write_png(out, len(panels) * w + (len(panels) - 1) * GAP, h, bytes(rows))


if __name__ == "__main__":
    main()
