#!/usr/bin/env python3
"""Writes the textured models of the texture scenes (run from this directory; plain Python):

textured_box.glb   a binary glTF box: 24 vertices with NORMAL and TEXCOORD_0, each face the whole
                   image (u right, v down the picture, as glTF's UV space runs), one material whose
                   baseColorTexture is a 64x64 PNG stored in the .glb's buffer (a bufferView image),
                   sampled with REPEAT and LINEAR_MIPMAP_LINEAR; baseColorFactor (1, 0.9, 0.8).
textured_cube.obj  the same box as OBJ with `vt` (v up, OBJ's convention) and a material whose
textured_cube.mtl  map_Kd is checker.png (made by make_textures.py).
"""
import json
import struct
import zlib

# Faces: (normal, u axis, v axis) of a unit box centred at the origin; counter-clockwise outside.
FACES = [
    ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
    ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
    ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
    ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
    ((0, 1, 0), (1, 0, 0), (0, 0, -1)),
    ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
]


def box():
    """Positions, normals, (s, t) with t up, and triangle indices."""
    pos, nrm, st, idx = [], [], [], []
    for n, u, v in FACES:
        base = len(pos)
        for a, b in ((0, 0), (1, 0), (1, 1), (0, 1)):
            p = [0.5 * n[k] + (a - 0.5) * u[k] + (b - 0.5) * v[k] for k in range(3)]
            pos.append(p)
            nrm.append(list(n))
            st.append((float(a), float(b)))
        idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return pos, nrm, st, idx


def png(width, height, pixel):
    rows = bytearray()
    for y in range(height):
        rows.append(0)
        for x in range(width):
            rows.extend(pixel(x, y))
    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(bytes(rows), 9)) + chunk(b"IEND", b""))


def tile(x, y):
    """A 64x64 picture: four coloured quarters (top left red, top right green, bottom left blue,
    bottom right white) under a dark 8-pixel grid, so orientation and filtering both show."""
    if x % 8 == 0 or y % 8 == 0:
        return (20, 20, 30, 255)
    top, left = y < 32, x < 32
    if top and left:
        return (220, 60, 50, 255)
    if top:
        return (60, 200, 80, 255)
    if left:
        return (50, 90, 220, 255)
    return (235, 235, 225, 255)


def glb(path):
    pos, nrm, st, idx = box()
    uv = [(s, 1.0 - t) for s, t in st]  # glTF: v runs down the picture
    image = png(64, 64, tile)
    blobs = [
        struct.pack("<%dH" % len(idx), *idx),
        b"".join(struct.pack("<3f", *p) for p in pos),
        b"".join(struct.pack("<3f", *n) for n in nrm),
        b"".join(struct.pack("<2f", *t) for t in uv),
        image,
    ]
    views, data = [], b""
    for blob in blobs:
        views.append({"buffer": 0, "byteOffset": len(data), "byteLength": len(blob)})
        data += blob + b"\0" * (-len(blob) % 4)
    for i in (1, 2, 3):
        views[i]["target"] = 34962
    views[0]["target"] = 34963
    doc = {
        "asset": {"version": "2.0", "generator": "glint make_textured_models.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": "box"}],
        "meshes": [{"name": "textured box", "primitives": [
            {"attributes": {"POSITION": 1, "NORMAL": 2, "TEXCOORD_0": 3}, "indices": 0, "material": 0}]}],
        "materials": [{"name": "tiles", "pbrMetallicRoughness": {
            "baseColorFactor": [1.0, 0.9, 0.8, 1.0], "baseColorTexture": {"index": 0},
            "metallicFactor": 0.0, "roughnessFactor": 0.6}}],
        "textures": [{"sampler": 0, "source": 0}],
        "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}],
        "images": [{"bufferView": 4, "mimeType": "image/png"}],
        "accessors": [
            {"bufferView": 0, "componentType": 5123, "count": len(idx), "type": "SCALAR"},
            {"bufferView": 1, "componentType": 5126, "count": len(pos), "type": "VEC3",
             "min": [-0.5, -0.5, -0.5], "max": [0.5, 0.5, 0.5]},
            {"bufferView": 2, "componentType": 5126, "count": len(nrm), "type": "VEC3"},
            {"bufferView": 3, "componentType": 5126, "count": len(uv), "type": "VEC2"},
        ],
        "bufferViews": views,
        "buffers": [{"byteLength": len(data)}],
    }
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    out = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(text) + 8 + len(data))
    out += struct.pack("<II", len(text), 0x4E4F534A) + text
    out += struct.pack("<II", len(data), 0x004E4942) + data
    with open(path, "wb") as f:
        f.write(out)


def obj(path, mtl):
    pos, nrm, st, idx = box()
    lines = ["# a unit box with per-face texture coordinates (make_textured_models.py)", "mtllib " + mtl]
    lines += ["v %g %g %g" % tuple(p) for p in pos]
    lines += ["vt %g %g" % t for t in st]
    lines += ["vn %g %g %g" % tuple(n) for n in nrm]
    lines.append("usemtl checker")
    for k in range(0, len(idx), 3):
        lines.append("f " + " ".join("%d/%d/%d" % (i + 1, i + 1, i + 1) for i in idx[k:k + 3]))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(mtl, "w") as f:
        f.write("# map_Kd modulates the lit colour (GL_MODULATE)\nnewmtl checker\nKa 1 1 1\nKd 1 1 1\n"
                "Ks 0.4 0.4 0.4\nNs 30\nmap_Kd checker.png\n")


if __name__ == "__main__":
    glb("textured_box.glb")
    obj("textured_cube.obj", "textured_cube.mtl")
