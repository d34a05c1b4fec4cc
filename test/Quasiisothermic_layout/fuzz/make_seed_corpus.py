#!/usr/bin/env python3
# Copyright (c) 2026 The Quasiisothermic_layout authors.
# SPDX-License-Identifier: GPL-3.0-or-later
#
# Writes the fuzzer's seed corpus: small valid and invalid meshes in OFF, OBJ, ASCII PLY
# and binary PLY. Each file starts with the format byte of qiso_fuzz_input (0 OFF, 1 OBJ,
# 2 PLY) followed by the file's content.
import os
import struct
import sys


def grid(n, scale=1.0):
    points, faces = [], []
    for j in range(n + 1):
        for i in range(n + 1):
            x, y = -1 + 2 * i / n, -1 + 2 * j / n
            points.append((scale * x, scale * y, scale * ((x * x - y * y) / 4 + x * y / 8)))
    for j in range(n):
        for i in range(n):
            a, b, c, d = j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i
            faces += [[a, b, c], [a, c, d]] if (i + j) % 2 == 0 else [[a, b, d], [b, c, d]]
    return points, faces


def quads(n):
    points, _ = grid(n)
    return points, [[j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i]
                    for j in range(n) for i in range(n)]


def off(points, faces):
    lines = ["OFF", f"{len(points)} {len(faces)} 0"]
    lines += [f"{p[0]!r} {p[1]!r} {p[2]!r}" for p in points]
    lines += [" ".join(map(str, [len(f)] + list(f))) for f in faces]
    return ("\n".join(lines) + "\n").encode()


def obj(points, faces):
    lines = [f"v {p[0]!r} {p[1]!r} {p[2]!r}" for p in points]
    lines += ["f " + " ".join(str(v + 1) for v in f) for f in faces]
    return ("\n".join(lines) + "\n").encode()


def ply_header(points, faces, fmt, coordinate="float", lst="uchar int"):
    return (f"ply\nformat {fmt} 1.0\nelement vertex {len(points)}\nproperty {coordinate} x\n"
            f"property {coordinate} y\nproperty {coordinate} z\nelement face {len(faces)}\n"
            f"property list {lst} vertex_indices\nend_header\n").encode()


def ply_ascii(points, faces):
    body = "".join(f"{p[0]!r} {p[1]!r} {p[2]!r}\n" for p in points)
    body += "".join(" ".join(map(str, [len(f)] + list(f))) + "\n" for f in faces)
    return ply_header(points, faces, "ascii") + body.encode()


def ply_binary(points, faces, big_endian=False):
    e = ">" if big_endian else "<"
    out = ply_header(points, faces, "binary_big_endian" if big_endian else "binary_little_endian")
    for p in points:
        out += struct.pack(e + "fff", *p)
    for f in faces:
        out += struct.pack(e + "B" + "i" * len(f), len(f), *f)
    return out


def main():
    target = sys.argv[1] if len(sys.argv) > 1 else "seeds"
    os.makedirs(target, exist_ok=True)
    OFF, OBJ, PLY = b"\x00", b"\x01", b"\x02"
    g3, g6 = grid(3), grid(6)
    seeds = {
        "off_grid3": OFF + off(*g3),
        "off_grid6": OFF + off(*g6),
        "off_quads": OFF + off(*quads(3)),
        "off_tiny_scale": OFF + off(*grid(3, 1e-6)),
        "off_huge_scale": OFF + off(*grid(3, 1e6)),
        "off_comments": OFF + b"# comment\nOFF\n# more\n3 1 0\n0 0 0 # a vertex\n1 0 0\n0 1 0\n3 0 1 2 255 0 0\n",
        "off_counts_on_keyword_line": OFF + b"OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
        "off_colors": OFF + b"COFF\n3 1 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1 1\n3 0 1 2\n",
        "off_normals": OFF + b"NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n",
        "off_homogeneous": OFF + b"4OFF\n3 1 0\n0 0 0 1\n2 0 0 2\n0 1 0 1\n3 0 1 2\n",
        "off_closed": OFF + b"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 2 0 3\n",
        "off_bowtie": OFF + b"OFF\n5 2 0\n0 0 0\n1 0 0\n0.5 0.5 0\n0 1 0\n1 1 0\n3 0 1 2\n3 2 4 3\n",
        "off_degenerate": OFF + b"OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n",
        "off_huge_count": OFF + b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n",
        "off_bad_index": OFF + b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
        "obj_grid3": OBJ + obj(*g3),
        "obj_quads": OBJ + obj(*quads(3)),
        "obj_slashes": OBJ + b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\n",
        "obj_relative": OBJ + b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n",
        "obj_duplicates": OBJ + b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 4 5 6\n",
        "obj_flipped": OBJ + b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 3 4\n",
        "ply_ascii_grid3": PLY + ply_ascii(*g3),
        "ply_binary_grid3": PLY + ply_binary(*g3),
        "ply_big_endian_grid3": PLY + ply_binary(*g3, big_endian=True),
        "ply_double": PLY + ply_header([0] * 3, [0], "ascii", "double", "uint uint") +
                      b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
        "ply_extra_element": PLY + b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             b"property float z\nproperty uchar red\nelement edge 1\nproperty int a\nproperty int b\n"
                             b"element face 1\nproperty list uchar int vertex_index\nproperty uchar red\nend_header\n"
                             b"0 0 0 1\n1 0 0 2\n0 1 0 3\n0 1\n3 0 1 2 4\n",
        "ply_huge_list": PLY + ply_header([0] * 3, [0], "binary_little_endian", "float", "uint int") +
                         struct.pack("<fffffffff", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<Iiii", 0xffffffff, 0, 1, 2),
    }
    for name, content in seeds.items():
        with open(os.path.join(target, name), "wb") as f:
            f.write(content)
    print(f"{len(seeds)} seeds in {target}")


if __name__ == "__main__":
    main()
