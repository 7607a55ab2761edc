#!/usr/bin/env python3
"""Writes the vertex-coloured models of the colour-material scenes (run from this directory):
color_sphere.obj  a UV sphere, `v x y z r g b` colours from the position, `vn` normals;
color_box.gltf    a box of two primitives with COLOR_0: four faces VEC4 normalized unsigned bytes,
                  two faces VEC3 floats (buffer as a data URI), one material with a base colour."""
import base64, json, math, struct

def sphere_obj(path, rings=12, segments=24):
    lines = ["# a UV sphere with vertex colours (make_color_models.py)"]
    verts = []
    for i in range(rings + 1):
        theta = math.pi * i / rings
        for j in range(segments + 1):
            phi = 2 * math.pi * j / segments
            x, y, z = math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi)
            r, g, b = 0.5 + 0.5 * x, 0.5 + 0.5 * y, 0.5 - 0.5 * z
            verts.append((x, y, z))
            lines.append("v %.6f %.6f %.6f %.4f %.4f %.4f" % (x, y, z, r, g, b))
    for x, y, z in verts:
        lines.append("vn %.6f %.6f %.6f" % (x, y, z))
    for i in range(rings):
        for j in range(segments):
            a = i * (segments + 1) + j + 1
            b, c, d = a + segments + 1, a + segments + 2, a + 1
            if i > 0: lines.append("f %d//%d %d//%d %d//%d" % (a, a, d, d, b, b))
            if i < rings - 1: lines.append("f %d//%d %d//%d %d//%d" % (d, d, c, c, b, b))
    open(path, "w").write("\n".join(lines) + "\n")

def box_gltf(path):
    # Faces: (normal, u axis, v axis); each face 4 vertices, 2 triangles (counter-clockwise outside).
    faces = [((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
             ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
             ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1))]
    def face_vertices(f):
        n, u, v = f
        out = []
        for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            out.append(tuple(0.5 * (n[k] + su * u[k] + sv * v[k]) for k in range(3)))
        return n, out
    def colour(p):
        return (p[0] + 0.5, p[1] + 0.5, p[2] + 0.5)
    buf = b""
    views, accessors, prims = [], [], []
    def add(data, target=None):
        nonlocal buf
        while len(buf) % 4: buf += b"\0"
        views.append({"buffer": 0, "byteOffset": len(buf), "byteLength": len(data), **({"target": target} if target else {})})
        buf += data
        return len(views) - 1
    for group, kind in ((faces[:4], "ubyte4"), (faces[4:], "float3")):
        pos, nrm, col, idx = [], [], [], []
        for f in group:
            n, vs = face_vertices(f)
            base = len(pos)
            for p in vs:
                pos.append(p); nrm.append(n); col.append(colour(p))
            idx += [base, base + 1, base + 2, base, base + 2, base + 3]
        pv = add(b"".join(struct.pack("<3f", *p) for p in pos), 34962)
        accessors.append({"bufferView": pv, "componentType": 5126, "count": len(pos), "type": "VEC3",
                          "min": [min(p[k] for p in pos) for k in range(3)], "max": [max(p[k] for p in pos) for k in range(3)]})
        pa = len(accessors) - 1
        nv = add(b"".join(struct.pack("<3f", *p) for p in nrm), 34962)
        accessors.append({"bufferView": nv, "componentType": 5126, "count": len(nrm), "type": "VEC3"}); na = len(accessors) - 1
        if kind == "ubyte4":
            cv = add(b"".join(struct.pack("<4B", *[round(255 * c) for c in cc], 255) for cc in col), 34962)
            accessors.append({"bufferView": cv, "componentType": 5121, "normalized": True, "count": len(col), "type": "VEC4"})
        else:
            cv = add(b"".join(struct.pack("<3f", *cc) for cc in col), 34962)
            accessors.append({"bufferView": cv, "componentType": 5126, "count": len(col), "type": "VEC3"})
        ca = len(accessors) - 1
        iv = add(b"".join(struct.pack("<H", i) for i in idx), 34963)
        accessors.append({"bufferView": iv, "componentType": 5123, "count": len(idx), "type": "SCALAR"}); ia = len(accessors) - 1
        prims.append({"attributes": {"POSITION": pa, "NORMAL": na, "COLOR_0": ca}, "indices": ia, "material": 0})
    g = {"asset": {"version": "2.0", "generator": "glint make_color_models.py"},
         "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "name": "box"}],
         "meshes": [{"name": "color_box", "primitives": prims}],
         "materials": [{"name": "tinted", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.9, 0.8, 1.0],
                                                                    "metallicFactor": 0.0, "roughnessFactor": 0.6}}],
         "buffers": [{"byteLength": len(buf), "uri": "data:application/octet-stream;base64," + base64.b64encode(buf).decode()}],
         "bufferViews": views, "accessors": accessors}
    open(path, "w").write(json.dumps(g, indent=1) + "\n")

if __name__ == "__main__":
    sphere_obj("color_sphere.obj")
    box_gltf("color_box.gltf")
