#!/usr/bin/env python3
"""Scenes with many ranged lights for render.gl.lighting (docs/scene-format.md#many-lights).

A 4 x 4 grid of spheres on a floor under N point and spot lights scattered above it, each with a
range, so that a pixel is reached by a few dozen lights at most. Writes one scene per light count
and lighting mode to OUT (default /tmp/many_lights):

  scripts/many_lights.py [--out DIR] [--size 1024] [--counts 8,64,256,1024,4096]

giving lights_N_MODE.json for MODE forward (N <= 64), clustered, deferred, clustered_nocull and
deferred_nocull (render.light_culling false). The lights come from a fixed seed: the same files
every run.
"""
import argparse
import json
import os
import random


def scene(count, mode, culling, size):
    rng = random.Random(13)
    lights = []
    for i in range(count):
        # Ranges shrink as lights multiply so that each pixel sees a similar few dozen.
        reach = max(0.6, 6.0 / (count ** 0.5)) * rng.uniform(1.0, 2.5)
        light = {
            "position": [rng.uniform(-6, 6), rng.uniform(0.3, 2.5), rng.uniform(-6, 6), 1],
            "frame": "world",
            "diffuse": [rng.uniform(0.2, 1), rng.uniform(0.2, 1), rng.uniform(0.2, 1)],
            "specular": [0.5, 0.5, 0.5],
            "attenuation": [1, 0, 0.5],
            "range": round(reach, 3),
        }
        if i % 4 == 3:  # every fourth a spot pointing down
            light["spot_direction"] = [rng.uniform(-0.3, 0.3), -1, rng.uniform(-0.3, 0.3)]
            light["spot_cutoff"] = 50
            light["spot_exponent"] = 4
        lights.append(light)
    objects = [{"name": "floor", "material": "floor", "shape": {"type": "plane", "size": [14, 14], "segments": 1},
                "transform": [{"rotate": [-90, 1, 0, 0]}]}]
    for gx in range(4):
        for gz in range(4):
            objects.append({"name": "ball_%d_%d" % (gx, gz), "material": "ball",
                            "shape": {"type": "sphere", "center": [-4.5 + 3 * gx, 0.8, -4.5 + 3 * gz], "radius": 0.8,
                                      "subdivisions": 4}})
    render = {"shading": "phong", "light_culling": culling, "gl": {"lighting": mode}}
    return {
        "image": {"width": size, "height": size, "background": [0.02, 0.02, 0.03]},
        "camera": {"eye": [0, 9, 11], "center": [0, 0, 0], "fovy": 50, "near": 1, "far": 40},
        "render": render,
        "light_model": {"ambient": [0.02, 0.02, 0.02]},
        "lights": lights,
        "materials": {
            "floor": {"ambient": [0.5, 0.5, 0.5], "diffuse": [0.7, 0.7, 0.7], "specular": [0.1, 0.1, 0.1], "shininess": 8},
            "ball": {"ambient": [0.5, 0.5, 0.5], "diffuse": [0.8, 0.8, 0.8], "specular": [0.6, 0.6, 0.6], "shininess": 40},
        },
        "objects": objects,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="/tmp/many_lights")
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--counts", default="8,64,256,1024,4096")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for count in [int(c) for c in args.counts.split(",")]:
        modes = [("forward", "forward", True)] if count <= 64 else []
        modes += [("clustered", "clustered", True), ("deferred", "deferred", True),
                  ("clustered_nocull", "clustered", False), ("deferred_nocull", "deferred", False)]
        for name, mode, culling in modes:
            path = os.path.join(args.out, "lights_%d_%s.json" % (count, name))
            with open(path, "w") as f:
                json.dump(scene(count, mode, culling, args.size), f, indent=1)
            print(path)


if __name__ == "__main__":
    main()
