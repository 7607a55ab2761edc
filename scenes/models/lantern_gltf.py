# Writes lantern.gltf beside this script: a glTF 2.0 example for glint (docs/scene-format.md#gltf):
# a node hierarchy, metallic-roughness materials, a mesh of two primitives, a mesh without normals,
# KHR_lights_punctual point, spot and directional lights and a camera. Run: python3 lantern_gltf.py
import json, struct, base64, math
bin_ = bytearray()
views, accessors = [], []
def add(data, fmt, comp, typ, count, target=None):
    global bin_
    while len(bin_) % 4: bin_.append(0)
    off = len(bin_)
    bin_ += struct.pack("<" + fmt * (len(data)), *data)
    v = {"buffer": 0, "byteOffset": off, "byteLength": len(bin_) - off}
    if target: v["target"] = target
    views.append(v)
    a = {"bufferView": len(views) - 1, "componentType": comp, "count": count, "type": typ}
    if typ == "VEC3":
        xs = [data[i::3] for i in range(3)]
        a["min"] = [min(x) for x in xs]; a["max"] = [max(x) for x in xs]
    accessors.append(a)
    return len(accessors) - 1
def vec3s(vs): return add([c for v in vs for c in v], "f", 5126, "VEC3", len(vs), 34962)
def idx(ix): return add(ix, "H", 5123, "SCALAR", len(ix), 34963)

def box(sx, sy, sz):
    P, N, I = [], [], []
    for axis in range(3):
        for sign in (1, -1):
            n = [0, 0, 0]; n[axis] = sign
            u = [0, 0, 0]; u[(axis + 1) % 3] = 1
            v = [0, 0, 0]; v[(axis + 2) % 3] = 1
            if sign < 0: u, v = v, u
            base = len(P)
            for (a, b) in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = [n[k] + a * u[k] + b * v[k] for k in range(3)]
                P.append((p[0] * sx / 2, p[1] * sy / 2, p[2] * sz / 2)); N.append(tuple(n))
            I += [base, base + 1, base + 2, base, base + 2, base + 3]
    return P, N, I

meshes = []
def box_mesh(name, s, mat):
    P, N, I = box(*s)
    meshes.append({"name": name, "primitives": [{"attributes": {"POSITION": vec3s(P), "NORMAL": vec3s(N)}, "indices": idx(I), "material": mat}]})
    return len(meshes) - 1

materials = [
    {"name": "stone", "pbrMetallicRoughness": {"baseColorFactor": [0.55, 0.52, 0.48, 1], "metallicFactor": 0, "roughnessFactor": 0.85}},
    {"name": "brass", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.7, 0.35, 1], "metallicFactor": 1, "roughnessFactor": 0.45}},
    {"name": "glass", "pbrMetallicRoughness": {"baseColorFactor": [0.7, 0.85, 1.0, 0.5], "metallicFactor": 0, "roughnessFactor": 0.15},
     "extensions": {"KHR_materials_ior": {"ior": 1.5}}},
    {"name": "ember", "pbrMetallicRoughness": {"baseColorFactor": [1, 0.6, 0.2, 1], "metallicFactor": 0, "roughnessFactor": 0.5},
     "emissiveFactor": [1, 0.55, 0.15]},
]
pedestal = box_mesh("pedestal", (1.2, 0.2, 1.2), 0)
column = box_mesh("column", (0.25, 1.0, 0.25), 1)
# The lamp: a glass box with an ember in its front, two primitives of one mesh.
P, N, I = box(0.6, 0.5, 0.6)
P2, N2, I2 = box(0.14, 0.14, 0.14)
P2 = [(x, y, z + 0.3) for (x, y, z) in P2]  # a glowing ember set into the front pane
meshes.append({"name": "lamp", "primitives": [
    {"attributes": {"POSITION": vec3s(P), "NORMAL": vec3s(N)}, "indices": idx(I), "material": 2},
    {"attributes": {"POSITION": vec3s(P2), "NORMAL": vec3s(N2)}, "indices": idx(I2), "material": 3}]})
lamp = len(meshes) - 1
# A pyramid roof without normals (glint gives it face normals), not indexed.
apex = (0, 0.35, 0); c = [(-0.4, 0, 0.4), (0.4, 0, 0.4), (0.4, 0, -0.4), (-0.4, 0, -0.4)]
tris = []
for k in range(4): tris += [c[k], c[(k + 1) % 4], apex]
tris += [c[0], c[3], c[2], c[0], c[2], c[1]]
meshes.append({"name": "roof", "primitives": [{"attributes": {"POSITION": vec3s(tris)}, "material": 1}]})
roof = len(meshes) - 1

def q(axis, deg):
    s = math.sin(math.radians(deg) / 2); return [axis[0] * s, axis[1] * s, axis[2] * s, math.cos(math.radians(deg) / 2)]
nodes = [
    {"name": "lantern", "children": [1, 2, 3, 4, 5], "rotation": q((0, 1, 0), 20)},
    {"name": "pedestal", "mesh": pedestal, "translation": [0, 0.1, 0]},
    {"name": "column", "mesh": column, "translation": [0, 0.7, 0]},
    {"name": "lamp", "mesh": lamp, "translation": [0, 1.45, 0], "rotation": q((0, 1, 0), 45)},
    {"name": "roof", "mesh": roof, "translation": [0, 1.7, 0], "rotation": q((0, 1, 0), 45)},
    {"name": "lamp light", "translation": [0, 1.45, 0], "extensions": {"KHR_lights_punctual": {"light": 0}}},
    {"name": "key light", "translation": [2.5, 3.5, 2.5],
     "rotation": None, "extensions": {"KHR_lights_punctual": {"light": 1}}},
    {"name": "moon", "rotation": q((1, 0, 0), -60), "extensions": {"KHR_lights_punctual": {"light": 2}}},
    {"name": "camera", "translation": [0, 1.6, 5.2], "rotation": q((1, 0, 0), -8), "camera": 0},
]
# Aim the key light at (0, 0.8, 0): rotate -z onto the direction.
def sub(a, b): return [a[i] - b[i] for i in range(3)]
def norm(a): l = math.sqrt(sum(x * x for x in a)); return [x / l for x in a]
def cross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
d = norm(sub([0, 0.8, 0], [2.5, 3.5, 2.5]))
z = [-c for c in d]; x = norm(cross([0, 1, 0], z)); y = cross(z, x)
R = [[x[r], y[r], z[r]] for r in range(3)]
w = math.sqrt(1 + R[0][0] + R[1][1] + R[2][2]) / 2
nodes[6]["rotation"] = [(R[2][1] - R[1][2]) / (4 * w), (R[0][2] - R[2][0]) / (4 * w), (R[1][0] - R[0][1]) / (4 * w), w]
doc = {
    "asset": {"version": "2.0", "generator": "scenes/models/lantern_gltf.py"},
    "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_ior"],
    "extensions": {"KHR_lights_punctual": {"lights": [
        {"name": "lamp", "type": "point", "color": [1, 0.7, 0.4], "intensity": 1.5},
        {"name": "key", "type": "spot", "color": [1, 1, 0.95], "intensity": 18, "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.5}},
        {"name": "moon", "type": "directional", "color": [0.5, 0.55, 0.8], "intensity": 0.35}]}},
    "scene": 0, "scenes": [{"name": "lantern", "nodes": [0, 6, 7, 8]}],
    "nodes": nodes, "meshes": meshes, "materials": materials,
    "cameras": [{"name": "overview", "type": "perspective", "perspective": {"yfov": 0.6, "znear": 0.5, "zfar": 50}}],
    "accessors": accessors, "bufferViews": views,
    "buffers": [{"byteLength": len(bin_), "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(bin_)).decode()}],
}
open(__import__("os").path.join(__import__("os").path.dirname(__import__("os").path.abspath(__file__)), "lantern.gltf"), "w").write(json.dumps(doc, indent=1) + "\n")
