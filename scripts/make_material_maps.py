#!/usr/bin/env python3
"""Writes the material-map textures of scenes/material_maps.json (scenes/models/tiles_*.png):
4 x 4 beveled tiles with grout, 128 x 128 texels each.

  tiles_base.png       base colour, linear values (a JSON scene reads texels as stored): clay tiles, grey grout
  tiles_mr.png         metallic-roughness (linear): G roughness 0.25 on tiles, 0.9 in the grout,
                       B metallic 1 on every other tile (a checker), 0 elsewhere
  tiles_normal.png     tangent-space normals (+X right, +Y up the picture, +Z out), from the
                       height field: 1 on a tile, falling linearly to 0 across its bevel
  tiles_occlusion.png  R: 1 on the tiles, 0.35 in the grout, ramping across the bevel

Only the Python standard library is used (zlib for the PNG stream)."""
import math
import os
import struct
import sys
import zlib

N = 128
TILES = 4
CELL = N // TILES
GROUT = 3.0    # texels of flat grout on each side of a cell edge (half the joint)
BEVEL = 5.0    # texels of slope between the grout and a tile's top


def height(x, y):
    """Height at texel centre (x, y), y counting rows from the top; 0 in the grout, 1 on a tile."""
    cx = (x % CELL) + 0.5
    cy = (y % CELL) + 0.5
    d = min(cx, CELL - cx, cy, CELL - cy)  # distance to the cell's edge
    return max(0.0, min(1.0, (d - GROUT) / BEVEL))


def tile_index(x, y):
    return (x // CELL, y // CELL)


def write_png(path, pixels, channels):
    raw = b"".join(b"\x00" + bytes(row) for row in pixels)
    color_type = {3: 2, 4: 6}[channels]
    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", N, N, 8, color_type, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(png)
    os.replace(tmp, path)


def byte(v):
    return max(0, min(255, int(round(v * 255.0))))


def main(out_dir):
    base, mr, normal, occ = [], [], [], []
    strength = 6.0  # slope scale: a bevel tilts the normal by atan(strength / BEVEL)
    for y in range(N):
        rb, rm, rn, ro = [], [], [], []
        for x in range(N):
            h = height(x, y)
            tx, ty = tile_index(x, y)
            on_tile = h > 0.0
            # Base colour: clay tiles varying a little per tile, grout grey.
            shade = 0.85 + 0.15 * (((tx * 7 + ty * 3) % 5) / 4.0)
            clay = (0.78 * shade, 0.42 * shade, 0.26 * shade)
            grout = (0.55, 0.55, 0.52)
            c = tuple(g + (k - g) * h for k, g in zip(clay, grout))
            rb += [byte(c[0]), byte(c[1]), byte(c[2])]
            metal = 1.0 if (tx + ty) % 2 == 0 and on_tile else 0.0
            rough = 0.9 + (0.25 - 0.9) * h
            rm += [0, byte(rough), byte(metal)]
            # Central differences of h; +Y up the picture is -row.
            dhdx = (height(min(x + 1, N - 1), y) - height(max(x - 1, 0), y)) / 2.0
            dhdy = -(height(x, min(y + 1, N - 1)) - height(x, max(y - 1, 0))) / 2.0
            n = (-strength * dhdx, -strength * dhdy, 1.0)
            ln = math.sqrt(sum(v * v for v in n))
            rn += [byte((v / ln + 1.0) / 2.0) for v in n]
            o = 0.35 + 0.65 * h
            ro += [byte(o), byte(o), byte(o)]
        base.append(rb)
        mr.append(rm)
        normal.append(rn)
        occ.append(ro)
    write_png(os.path.join(out_dir, "tiles_base.png"), base, 3)
    write_png(os.path.join(out_dir, "tiles_mr.png"), mr, 3)
    write_png(os.path.join(out_dir, "tiles_normal.png"), normal, 3)
    write_png(os.path.join(out_dir, "tiles_occlusion.png"), occ, 3)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "scenes", "models"))
