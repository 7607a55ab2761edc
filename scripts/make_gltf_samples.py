#!/usr/bin/env python3
"""Writes the generated glTF files of tests/data/gltf/generated/ (embedded: buffers and images as
data URIs), equivalents of the glTF sample models whose textures are too large to keep in the
repository:

  alpha_modes.gltf   three quads side by side: OPAQUE, MASK (alphaCutoff 0.5, a base colour texture
                     whose left half has alpha 64 and right half 192) and BLEND (baseColorFactor
                     alpha 0.5), like AlphaBlendModeTest
  normal_mapped.gltf a quad with NORMAL, TANGENT and TEXCOORD_0 and a normal texture whose left half
                     leans +X and right half -X in tangent space, like NormalTangentTest; its
                     tangents point along -u (w = -1) to check that the file's are used
  helmet_like.gltf   a quad with the material shape of DamagedHelmet: metallic 1, roughness 1,
                     emissiveFactor [1, 1, 1] times an emissive texture (black but for one lit
                     quarter), a metallic-roughness texture (B metal, G roughness) and an occlusion
                     texture (R) in one image as the helmet packs them

Every image is 4 x 4 texels; tests/gl/gltf_samples_test.cpp states the texel values it checks.
Only the Python standard library is used."""
import base64
import json
import os
import struct
import sys
import zlib


def png(width, height, rows, channels):
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    ct = {3: 2, 4: 6}[channels]
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, ct, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def image_uri(data):
    return "data:image/png;base64," + base64.b64encode(data).decode()


def halves(left, right):
    """A 4 x 4 image, `left` in columns 0-1 and `right` in columns 2-3 (pixel tuples)."""
    return [list(left) * 2 + list(right) * 2 for _ in range(4)]


class Builder:
    def __init__(self):
        self.data = bytearray()
        self.doc = {"asset": {"version": "2.0", "generator": "glint scripts/make_gltf_samples.py"},
                    "scene": 0, "scenes": [{"nodes": []}], "nodes": [], "meshes": [], "materials": [],
                    "accessors": [], "bufferViews": [], "buffers": []}

    def accessor(self, values, kind, components):
        while len(self.data) % 4:
            self.data.append(0)
        offset = len(self.data)
        if kind == "index":
            for v in values:
                self.data += struct.pack("<H", v)
            self.doc["bufferViews"].append({"buffer": 0, "byteOffset": offset, "byteLength": len(values) * 2, "target": 34963})
            self.doc["accessors"].append({"bufferView": len(self.doc["bufferViews"]) - 1, "componentType": 5123,
                                          "count": len(values), "type": "SCALAR"})
        else:
            flat = [c for v in values for c in v]
            for c in flat:
                self.data += struct.pack("<f", c)
            self.doc["bufferViews"].append({"buffer": 0, "byteOffset": offset, "byteLength": len(flat) * 4, "target": 34962})
            acc = {"bufferView": len(self.doc["bufferViews"]) - 1, "componentType": 5126, "count": len(values),
                   "type": {2: "VEC2", 3: "VEC3", 4: "VEC4"}[components]}
            if kind == "position":
                acc["min"] = [min(v[k] for v in values) for k in range(3)]
                acc["max"] = [max(v[k] for v in values) for k in range(3)]
            self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def quad(self, x0, x1, material, tangent=None):
        """A quad in z = 0 from (x0, -1) to (x1, 1), facing +z, UV (0, 0) at the top left."""
        pos = [(x0, -1.0, 0.0), (x1, -1.0, 0.0), (x1, 1.0, 0.0), (x0, 1.0, 0.0)]
        attrs = {"POSITION": self.accessor(pos, "position", 3),
                 "NORMAL": self.accessor([(0.0, 0.0, 1.0)] * 4, "normal", 3),
                 "TEXCOORD_0": self.accessor([(0.0, 1.0), (1.0, 1.0), (1.0, 0.0), (0.0, 0.0)], "uv", 2)}
        if tangent:
            attrs["TANGENT"] = self.accessor([tangent] * 4, "tangent", 4)
        self.doc["meshes"].append({"primitives": [{"attributes": attrs, "indices": self.accessor([0, 1, 2, 0, 2, 3], "index", 1),
                                                   "material": material}]})
        self.doc["nodes"].append({"mesh": len(self.doc["meshes"]) - 1})
        self.doc["scenes"][0]["nodes"].append(len(self.doc["nodes"]) - 1)

    def texture(self, data):
        self.doc.setdefault("images", []).append({"uri": image_uri(data)})
        # NEAREST filters: each half's texels are read exactly.
        self.doc.setdefault("samplers", [{"magFilter": 9728, "minFilter": 9728}])
        self.doc.setdefault("textures", []).append({"source": len(self.doc["images"]) - 1, "sampler": 0})
        return len(self.doc["textures"]) - 1

    def write(self, path):
        self.doc["buffers"] = [{"byteLength": len(self.data),
                                "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.data)).decode()}]
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(self.doc, f, indent=1)
            f.write("\n")
        os.replace(tmp, path)


def alpha_modes(out):
    b = Builder()
    tex = b.texture(png(4, 4, halves((255, 255, 255, 64), (255, 255, 255, 192)), 4))
    b.doc["materials"] = [
        {"name": "opaque", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.2, 0.2, 0.3], "metallicFactor": 0, "roughnessFactor": 1}},
        {"name": "mask", "alphaMode": "MASK", "alphaCutoff": 0.5,
         "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.8, 0.2, 1], "baseColorTexture": {"index": tex},
                                  "metallicFactor": 0, "roughnessFactor": 1}},
        {"name": "blend", "alphaMode": "BLEND",
         "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.2, 0.8, 0.5], "metallicFactor": 0, "roughnessFactor": 1}}]
    b.quad(-3.0, -1.0, 0)
    b.quad(-1.0, 1.0, 1)
    b.quad(1.0, 3.0, 2)
    b.write(os.path.join(out, "alpha_modes.gltf"))


def normal_mapped(out):
    b = Builder()
    # Left half leans +X in tangent space (b = (0.6, 0, 0.8)), right half -X.
    left, right = (204, 128, 230), (51, 128, 230)
    tex = b.texture(png(4, 4, halves(left, right), 3))
    b.doc["materials"] = [{"name": "normal mapped", "normalTexture": {"index": tex},
                           "pbrMetallicRoughness": {"baseColorFactor": [0.7, 0.7, 0.7, 1], "metallicFactor": 0, "roughnessFactor": 0.6}}]
    b.quad(-1.0, 1.0, 0, tangent=(-1.0, 0.0, 0.0, -1.0))
    b.write(os.path.join(out, "normal_mapped.gltf"))


def helmet_like(out):
    b = Builder()
    # Emissive: black except the top-left quarter, sRGB (255, 128, 0).
    emissive = [[(255, 128, 0) if (x < 2 and y < 2) else (0, 0, 0) for x in range(4)] for y in range(4)]
    emissive = [[c for p in row for c in p] for row in emissive]
    # Occlusion (R), roughness (G), metal (B) packed as the helmet's file does: left half R 255 G 64 B 255
    # (polished metal, unoccluded), right half R 128 G 230 B 0 (rough dielectric, half occluded).
    orm = png(4, 4, halves((255, 64, 255), (128, 230, 0)), 3)
    base = b.texture(png(4, 4, halves((200, 160, 120), (200, 160, 120)), 3))
    em = b.texture(png(4, 4, emissive, 3))
    packed = b.texture(orm)
    b.doc["materials"] = [{"name": "helmet-like", "emissiveFactor": [1, 1, 1], "emissiveTexture": {"index": em},
                           "occlusionTexture": {"index": packed},
                           "pbrMetallicRoughness": {"baseColorTexture": {"index": base}, "metallicRoughnessTexture": {"index": packed},
                                                    "metallicFactor": 1, "roughnessFactor": 1}}]
    b.quad(-1.0, 1.0, 0)
    b.write(os.path.join(out, "helmet_like.gltf"))


def main(out):
    os.makedirs(out, exist_ok=True)
    alpha_modes(out)
    normal_mapped(out)
    helmet_like(out)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "tests", "data", "gltf", "generated"))
