#!/usr/bin/env python3
"""The poles of the CORDIC normals' polar angles on the view axis or on a perpendicular one:
one teapot of scenes/teapot_cordic.toml (its camera, light and material) rendered with each
core and each `pole_axis`, against its f64-normal Phong reference. Prints a Markdown table:
the PSNR agr prints, the worst pixel (largest channel difference, 8-bit levels) and the
pixels off by more than 8 levels, from the two PNGs agr writes.

Usage: scripts/lib/pole-axis.py AGR WORKDIR (run from the repository root).
"""
import os
import re
import struct
import subprocess
import sys
import zlib


def read_png(path):
    """An 8-bit RGB or RGBA PNG without interlace (what agr writes): (width, height, channels, rows)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    pos, idat, w = 8, b"", None
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and colour in (2, 6) and interlace == 0, f"{path}: unsupported PNG"
            ch = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
    raw = zlib.decompress(idat)
    stride = w * ch
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - ch] if i >= ch else 0
            b = prev[i]
            c = prev[i - ch] if i >= ch else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return w, h, ch, rows


def compare(frame, reference):
    w, h, ch, a = read_png(frame)
    w2, h2, ch2, b = read_png(reference)
    assert (w, h, ch) == (w2, h2, ch2), "frame and reference differ in size"
    worst, over = 0, 0
    for ra, rb in zip(a, b):
        for x in range(w):
            d = max(abs(ra[x * ch + k] - rb[x * ch + k]) for k in range(3))
            worst = max(worst, d)
            over += d > 8
    return worst, over


def main():
    agr, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    scene = open("scenes/teapot_cordic.toml").read()
    head = scene[:scene.index("[[object]]")]
    mesh = os.path.abspath("data/teapot.obj")
    cores = [("paper, 6 iterations", 'preset = "paper", iters = 6'),
             ("paper, 8 iterations", 'preset = "paper", iters = 8'),
             ("paper, 10 iterations", 'preset = "paper", iters = 10'),
             ("accurate (W = 16)", 'preset = "accurate"')]
    axes = ["view", "x", "y"]
    print("| CORDIC | " + " | ".join(f"{a} axis: PSNR, worst pixel, pixels off by more than 8" for a in axes) + " |")
    print("|---|" + "---|" * len(axes))
    for label, cordic in cores:
        cells = []
        for axis in axes:
            tag = re.sub(r"\W+", "_", f"{label}_{axis}").strip("_")
            path = os.path.join(work, tag + ".toml")
            with open(path, "w") as f:
                f.write(head)
                f.write(f'[[object]]\nname = "teapot"\nmesh = "{mesh}"\nposition = [0, 0, 0]\nrotation = [0, 30, 0]\n'
                        f'normals = "cordic"\npole_axis = "{axis}"\ncordic = {{ {cordic} }}\n'
                        '[object.material]\ncolor = [0.85, 0.55, 0.25]\nks = 0.5\nshininess = 30\n')
            out = os.path.join(work, tag)
            text = subprocess.run([agr, "render", path, "--out", out, "--reference"], check=True, capture_output=True, text=True).stdout
            psnr = re.search(r"PSNR ([0-9.]+) dB", text).group(1)
            worst, over = compare(os.path.join(out, "frame_0000.png"), os.path.join(out, "reference_0000.png"))
            cells.append(f"{psnr} dB, {worst}, {over}")
        print(f"| {label} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
