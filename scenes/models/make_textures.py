#!/usr/bin/env python3
"""Writes the example textures next to this script (plain Python: zlib and struct only).

checker.png  256x256, 8x8 squares of 32 pixels, cream and brick red: shows filtering and mipmaps.
uvgrid.png   256x256, red = s and green = t ramps under a dark grid every 32 pixels, and a white
             square in the (s, t) = (0, 0) corner cell: shows each shape's parameterisation,
             its orientation and its seams.
decal.png    128x128, a yellow disc with a dark ring on a transparent background (alpha 0 outside):
             for the decal environment, which shows the material's lit colour where alpha is 0.

Images are written top row first, as PNG stores them; glint flips them so that t = 0 is the
bottom row, so the uvgrid's (0, 0) cell is its bottom-left corner as the picture is viewed.
"""
import os
import struct
import zlib


def write_png(path, width, height, pixel):
    rows = bytearray()
    for y in range(height):
        rows.append(0)  # filter: none
        for x in range(width):
            rows.extend(pixel(x, y))
    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n"
    png += chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0))  # RGBA8
    png += chunk(b"IDAT", zlib.compress(bytes(rows), 9))
    png += chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def checker(x, y):
    return (236, 224, 200, 255) if (x // 32 + y // 32) % 2 == 0 else (150, 40, 30, 255)


def uvgrid(x, y):
    s = x / 255.0
    t = (255 - y) / 255.0  # the picture's bottom row is t = 0
    if x % 32 in (0, 31) or y % 32 in (0, 31):
        return (30, 30, 40, 255)
    if x < 32 and y >= 224:  # the (0, 0) cell, bottom left
        return (255, 255, 255, 255)
    return (int(round(40 + 215 * s)), int(round(40 + 215 * t)), 90, 255)


def decal(x, y):
    dx, dy = x - 63.5, y - 63.5
    r = (dx * dx + dy * dy) ** 0.5
    if r < 44:
        return (250, 210, 40, 255)
    if r < 54:
        return (60, 30, 10, 255)
    return (0, 0, 0, 0)


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    write_png(os.path.join(here, "checker.png"), 256, 256, checker)
    write_png(os.path.join(here, "uvgrid.png"), 256, 256, uvgrid)
    write_png(os.path.join(here, "decal.png"), 128, 128, decal)
