#!/usr/bin/env python3
"""Writes bench/scenes/generated/textured_100k.glb: a UV sphere of 99,904 triangles (224 stacks x
224 slices, one triangle per cell in the pole rows), with normals, TEXCOORD_0 and scenes/models/uvgrid.png
embedded as its base colour texture (metallic 0, roughness 0.5): the 100k-triangle textured glTF
of docs/PERFORMANCE.md. Generated, not stored (about 2.4 MB). Usage: make_textured_glb.py [OUT]"""
import json, math, os, struct, sys

here = os.path.dirname(os.path.abspath(__file__))
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "generated", "textured_100k.glb")
stacks, slices = 224, 224
pos, nrm, uv = [], [], []
for i in range(stacks + 1):
    theta = math.pi * i / stacks
    for j in range(slices + 1):
        phi = 2 * math.pi * j / slices
        n = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
        pos.append(n)
        nrm.append(n)
        uv.append((j / slices, i / stacks))  # glTF: v down the image
idx = []
row = slices + 1
for i in range(stacks):
    for j in range(slices):
        a, b, c, d = i * row + j, (i + 1) * row + j, (i + 1) * row + j + 1, i * row + j + 1
        if i != 0:
            idx += [a, b, d]
        if i != stacks - 1:
            idx += [b, c, d]
png = open(os.path.join(here, "..", "..", "scenes", "models", "uvgrid.png"), "rb").read()

def pad(b, fill=b"\0"):
    return b + fill * ((4 - len(b) % 4) % 4)

blobs = [b"".join(struct.pack("<3f", *p) for p in pos), b"".join(struct.pack("<3f", *p) for p in nrm),
         b"".join(struct.pack("<2f", *t) for t in uv), b"".join(struct.pack("<I", k) for k in idx), png]
views, data = [], b""
for k, blob in enumerate(blobs):
    view = {"buffer": 0, "byteOffset": len(data), "byteLength": len(blob)}
    if k < 3:
        view["target"] = 34962
    elif k == 3:
        view["target"] = 34963
    views.append(view)
    data += pad(blob)
lo = [min(p[a] for p in pos) for a in range(3)]
hi = [max(p[a] for p in pos) for a in range(3)]
doc = {
    "asset": {"version": "2.0", "generator": "glint bench/scenes/make_textured_glb.py"},
    "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "name": "sphere"}],
    "meshes": [{"name": "sphere", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                                  "indices": 3, "material": 0}]}],
    "materials": [{"name": "uv grid", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0},
                                                               "metallicFactor": 0.0, "roughnessFactor": 0.5}}],
    "textures": [{"source": 0, "sampler": 0}], "samplers": [{"magFilter": 9729, "minFilter": 9987}],
    "images": [{"bufferView": 4, "mimeType": "image/png"}],
    "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": len(pos), "type": "VEC3", "min": lo, "max": hi},
        {"bufferView": 1, "componentType": 5126, "count": len(nrm), "type": "VEC3"},
        {"bufferView": 2, "componentType": 5126, "count": len(uv), "type": "VEC2"},
        {"bufferView": 3, "componentType": 5125, "count": len(idx), "type": "SCALAR"}],
    "bufferViews": views, "buffers": [{"byteLength": len(data)}],
}
js = pad(json.dumps(doc, separators=(",", ":")).encode(), b" ")
glb = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(data))
glb += struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(data), 0x004E4942) + data
os.makedirs(os.path.dirname(out), exist_ok=True)
open(out, "wb").write(glb)
print(f"{out}: {len(idx) // 3} triangles, {len(pos)} vertices, {len(glb)} bytes")
