#!/usr/bin/env python3
"""Writes the seed corpora of the libFuzzer harnesses (test/fuzz/<harness>/, docs/fuzzing.md):
small valid inputs of each format and the bad classes a node must survive (short data, a lying header,
garbage, truncation, wrong format). Deterministic; run it again after changing a harness's
input layout: /usr/bin/python3 test/fuzz/make_seeds.py. The world corpus also takes the shipped
worlds (config/worlds, test/data/worlds) as they are. Inputs a fuzzer found and a fix made pass
(regress-*, copied from $ME_WS/fuzz/artifacts) are kept."""
import math
import os
import shutil
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def write(harness, name, data):
    d = os.path.join(HERE, harness)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def clean(harness):
    """Removes the generated seeds; inputs the fuzzer found (regress-*) stay."""
    d = os.path.join(HERE, harness)
    os.makedirs(d, exist_ok=True)
    for f in os.listdir(d):
        if not f.startswith("regress-"):
            os.remove(os.path.join(d, f))


# --- cloud_decode: the harness's field-by-field message layout --------------------------------
FLOAT32, FLOAT64, UINT8, UINT16 = 7, 8, 2, 4


def cloud(height, width, point_step, row_step, fields, data, bigendian=0, flags=0):
    out = struct.pack("<IIIIBBB", height, width, point_step, row_step, bigendian, flags,
                      len(fields))
    for name, offset, datatype, count in fields:
        out += struct.pack("<B", len(name)) + name.encode() + struct.pack("<IBI", offset,
                                                                           datatype, count)
    return out + data


XYZ = [("x", 0, FLOAT32, 1), ("y", 4, FLOAT32, 1), ("z", 8, FLOAT32, 1)]
XYZIT = XYZ + [("intensity", 12, FLOAT32, 1), ("traversability", 16, FLOAT32, 1)]


def cloud_seeds():
    clean("cloud_decode")
    pts = b"".join(struct.pack("<fff", i, 2.0 * i, -0.5) for i in range(3))
    write("cloud_decode", "valid_xyz", cloud(1, 3, 12, 36, XYZ, pts))
    pts5 = b"".join(struct.pack("<fffff", i, 1.0, 0.2, 30.0, 0.8) for i in range(4))
    write("cloud_decode", "valid_xyzit", cloud(1, 4, 20, 80, XYZIT, pts5, flags=1))
    # 2 x 2 organised, 4 bytes of padding per row, a NaN point
    row = struct.pack("<fff", 1, 2, 3) + struct.pack("<fff", math.nan, 0, 0) + b"\0" * 4
    write("cloud_decode", "organised_padded_nan", cloud(2, 2, 12, 28, XYZ, row * 2))
    xyz64 = [("x", 0, FLOAT64, 1), ("y", 8, FLOAT64, 1), ("z", 16, FLOAT64, 1),
             ("ring", 24, UINT16, 1)]
    write("cloud_decode", "valid_float64_ring",
          cloud(1, 2, 26, 52, xyz64, struct.pack("<dddH", 1e40, 0, 0, 3) +
                struct.pack("<dddH", 1, 2, 3, 4)))
    write("cloud_decode", "empty_cloud", cloud(0, 0, 12, 0, XYZ, b""))
    # the bad classes
    write("cloud_decode", "short_data", cloud(1, 100, 12, 1200, XYZ, pts))
    write("cloud_decode", "long_data", cloud(1, 3, 12, 36, XYZ, pts + b"\0" * 12))
    write("cloud_decode", "lying_row_step", cloud(1, 3, 12, 24, XYZ, pts[:24]))
    write("cloud_decode", "field_beyond_point_step",
          cloud(1, 3, 12, 36, XYZ[:2] + [("z", 10, FLOAT32, 1)], pts))
    write("cloud_decode", "no_z", cloud(1, 3, 12, 36, XYZ[:2], pts))
    write("cloud_decode", "int_x", cloud(1, 3, 12, 36, [("x", 0, UINT8, 1)] + XYZ[1:], pts))
    write("cloud_decode", "big_endian", cloud(1, 3, 12, 36, XYZ, pts, bigendian=1))
    write("cloud_decode", "huge_counts", cloud(0xFFFFFFFF, 0xFFFFFFFF, 0xFFFFFFFF, 0xFFFFFFFF,
                                                XYZ, pts))
    write("cloud_decode", "missing_required_traversability",
          cloud(1, 3, 12, 36, XYZ, pts, flags=1))
    write("cloud_decode", "garbage", bytes((i * 37 + 11) % 256 for i in range(97)))


# --- PCD, PLY, KITTI .bin ----------------------------------------------------------------------
def pcd_header(fields, sizes, types, width, height, data, points=None, counts=None):
    h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
    h += "FIELDS " + " ".join(fields) + "\nSIZE " + " ".join(map(str, sizes)) + "\n"
    h += "TYPE " + " ".join(types) + "\nCOUNT " + " ".join(map(str, counts or [1] * len(fields)))
    h += "\nWIDTH %d\nHEIGHT %d\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA %s\n" % (
        width, height, width * height if points is None else points, data)
    return h.encode()


def lzf_literal(raw):
    """An LZF stream of literal runs only (valid input for any LZF decoder)."""
    out = b""
    for i in range(0, len(raw), 32):
        chunk = raw[i:i + 32]
        out += bytes([len(chunk) - 1]) + chunk
    return out


def pcd_seeds():
    clean("pcd")
    xyzi = ["x", "y", "z", "intensity"]
    pts = [(0.5 * i, 1.0 - i, 0.25, 10.0 * i) for i in range(4)]
    ascii_body = "".join("%g %g %g %g\n" % p for p in pts) + "nan nan nan 0\n"
    write("pcd", "ascii.pcd", pcd_header(xyzi, [4] * 4, "FFFF", 5, 1, "ascii") +
          ascii_body.encode())
    binary = b"".join(struct.pack("<ffff", *p) for p in pts)
    write("pcd", "binary.pcd", pcd_header(xyzi, [4] * 4, "FFFF", 2, 2, "binary") + binary)
    soa = b"".join(struct.pack("<4f", *[p[k] for p in pts]) for k in range(4))
    comp = lzf_literal(soa)
    write("pcd", "binary_compressed.pcd",
          pcd_header(xyzi, [4] * 4, "FFFF", 4, 1, "binary_compressed") +
          struct.pack("<II", len(comp), len(soa)) + comp)
    write("pcd", "rgb_u8_double.pcd",
          pcd_header(["x", "y", "z", "rgb", "t"], [8, 8, 8, 4, 1], "FFFUU", 1, 1, "binary") +
          struct.pack("<dddIB", 1, 2, 3, 0xFF00FF, 7))
    # the bad classes
    write("pcd", "lying_points.pcd",
          pcd_header(xyzi, [4] * 4, "FFFF", 2000000000, 1, "binary") + binary)
    write("pcd", "lying_compressed_size.pcd",
          pcd_header(xyzi, [4] * 4, "FFFF", 4000000, 1, "binary_compressed") +
          struct.pack("<II", len(comp), 64000000) + comp)
    write("pcd", "truncated.pcd", pcd_header(xyzi, [4] * 4, "FFFF", 4, 1, "binary") +
          binary[:40])
    write("pcd", "no_xyz.pcd", pcd_header(["a", "b"], [4, 4], "FF", 1, 1, "ascii") + b"1 2\n")
    write("pcd", "no_data_line.pcd", b"VERSION 0.7\nFIELDS x y z\n")
    write("pcd", "garbage.pcd", bytes((i * 91 + 7) % 256 for i in range(300)))
    write("pcd", "ply_named_pcd.pcd", b"ply\nformat ascii 1.0\nend_header\n")


def ply_header(fmt, n, props, extra=""):
    h = "ply\nformat %s 1.0\ncomment fuzz seed\n%selement vertex %d\n" % (fmt, extra, n)
    h += "".join("property %s %s\n" % p for p in props)
    return h


def ply_seeds():
    clean("ply")
    props = [("float", "x"), ("float", "y"), ("float", "z"), ("uchar", "intensity")]
    pts = [(0.5 * i, 1.0 - i, 0.25, 3 * i) for i in range(3)]
    face = "element face 1\nproperty list uchar int vertex_indices\n"
    write("ply", "ascii.ply", ply_header("ascii", 3, props) + face + "end_header\n" +
          "".join("%g %g %g %d\n" % p for p in pts) + "3 0 1 2\n")
    write("ply", "binary_le.ply", ply_header("binary_little_endian", 3, props).encode() +
          b"end_header\n" + b"".join(struct.pack("<fffB", *p) for p in pts))
    write("ply", "binary_be_double.ply",
          ply_header("binary_big_endian", 2, [("double", "x"), ("double", "y"),
                                              ("double", "z")]).encode() + b"end_header\n" +
          struct.pack(">dddddd", 1, 2, 3, 4, 5, 6))
    write("ply", "element_before_vertices.ply",
          ply_header("binary_little_endian", 1, props[:3],
                     "element camera 2\nproperty float k\n").encode() + b"end_header\n" +
          struct.pack("<ff", 9, 9) + struct.pack("<fff", 1, 2, 3))
    # the bad classes
    write("ply", "lying_count.ply", ply_header("binary_little_endian", 40000000,
                                               props).encode() + b"end_header\n" + b"\0" * 26)
    write("ply", "truncated.ply", ply_header("ascii", 3, props) + "end_header\n1 2 3 4\n")
    write("ply", "no_end_header.ply", ply_header("ascii", 3, props))
    write("ply", "int_xyz.ply", ply_header("ascii", 1, [("int", "x"), ("int", "y"),
                                                        ("int", "z")]) + "end_header\n1 2 3\n")
    write("ply", "garbage.ply", bytes((i * 53 + 3) % 256 for i in range(200)))


def bin_seeds():
    clean("kitti_bin")
    write("kitti_bin", "two_points.bin", struct.pack("<8f", 1, 2, 3, 0.5, 4, 5, 6, 0.25))
    write("kitti_bin", "nan_and_huge.bin", struct.pack("<8f", math.nan, 0, 0, 0, 1e30, 0, 0, 0))
    write("kitti_bin", "not_multiple_of_16.bin", b"\1" * 17)
    write("kitti_bin", "garbage.bin", bytes((i * 29 + 5) % 256 for i in range(64)))


# --- TSDF and elevation map files --------------------------------------------------------------
def fnv1a64(data):
    h = 14695981039346656037
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def tsdf_file(voxel, n, blocks, claimed=None, version=1, magic=b"METSDF\r\n"):
    out = magic + struct.pack("<IdIQ", version, voxel, n, len(blocks) if claimed is None
                              else claimed)
    for index, voxels in blocks:
        out += struct.pack("<iii", *index) + voxels
    return out + struct.pack("<Q", fnv1a64(out))


def tsdf_seeds():
    clean("tsdf_map")
    unobserved = struct.pack("<ffff", 0, 0, math.nan, 0) * 512
    surface = b"".join(struct.pack("<ffff", 0.05 * ((i % 8) - 4), 1.0 + i % 3, 0.6, 1.0)
                       for i in range(512))
    write("tsdf_map", "empty_map", tsdf_file(0.1, 8, []))
    write("tsdf_map", "one_block", tsdf_file(0.1, 8, [((0, 0, 0), surface)]))
    write("tsdf_map", "two_blocks_negative_index",
          tsdf_file(0.2, 8, [((-3, 1, -1), unobserved), ((0, 0, 0), surface)]))
    # the bad classes
    write("tsdf_map", "lying_block_count", tsdf_file(0.1, 8, [((0, 0, 0), surface)], claimed=318))
    write("tsdf_map", "truncated", tsdf_file(0.1, 8, [((0, 0, 0), surface)])[:3000])
    write("tsdf_map", "bad_version", tsdf_file(0.1, 8, [], version=7))
    write("tsdf_map", "bad_geometry", tsdf_file(-0.1, 12, []))
    write("tsdf_map", "extreme_block_index",
          tsdf_file(0.1, 8, [((2**31 - 1, -2**31, 0), surface)]))
    write("tsdf_map", "duplicate_blocks",
          tsdf_file(0.1, 8, [((1, 1, 1), surface), ((1, 1, 1), unobserved)]))
    write("tsdf_map", "garbage", bytes((i * 13 + 1) % 256 for i in range(120)))


def elevation_file(res, sx, sy, gx0, gy0, heights, variances, magic=b"MEELEVMP", version=1):
    out = magic + struct.pack("<I4xdiiii", version, res, sx, sy, gx0, gy0)
    out += struct.pack("<%df" % len(heights), *heights)
    out += struct.pack("<%df" % len(variances), *variances)
    return out + struct.pack("<I", zlib.crc32(out))


def elevation_seeds():
    clean("elevation_map")
    n = 32 * 32
    heights = [0.01 * (i % 32) if i % 7 else math.nan for i in range(n)]
    variances = [1e-4] * n
    write("elevation_map", "valid_32x32", elevation_file(0.1, 32, 32, -16, -16, heights, variances))
    step = [0.0 if (i % 32) < 16 else 0.4 for i in range(16 * 16 * 4)]
    write("elevation_map", "step_64x16", elevation_file(0.05, 64, 16, 100, -8,
                                                         step[:1024], [1e-3] * 1024))
    # the bad classes
    write("elevation_map", "lying_size",
          elevation_file(0.1, 30000, 30000, 0, 0, heights, variances))
    write("elevation_map", "truncated",
          elevation_file(0.1, 32, 32, -16, -16, heights, variances)[:2000])
    write("elevation_map", "bad_magic",
          elevation_file(0.1, 32, 32, 0, 0, heights, variances, magic=b"NOTAMAP!"))
    write("elevation_map", "origin_overflow",
          elevation_file(0.1, 32, 32, 2**31 - 10, -2**31, heights, variances))
    write("elevation_map", "inf_heights_negative_variance",
          elevation_file(0.1, 32, 32, 0, 0, [math.inf, -math.inf] * (n // 2), [-1.0] * n))
    write("elevation_map", "garbage", bytes((i * 71 + 9) % 256 for i in range(64)))


# --- world files -------------------------------------------------------------------------------
def world_seeds():
    clean("world")
    for d in (os.path.join(ROOT, "config", "worlds"), os.path.join(ROOT, "test", "data", "worlds")):
        for f in sorted(os.listdir(d)):
            if f.endswith(".yaml"):
                shutil.copy(os.path.join(d, f), os.path.join(HERE, "world", f))
    small = ("name: tiny\nstart: {position: [1.0, 0.0, 0.0]}\n"
             "tunnels:\n  - {points: [[0, 0, 0], [6, 0, 0]], width_m: 3.0, height_m: 2.5}\n")
    write("world", "tiny.yaml", small)
    write("world", "bad_unknown_key.yaml", small + "tunels: []\n")
    write("world", "bad_not_a_map.yaml", "- just\n- a list\n")
    write("world", "bad_nan.yaml", small.replace("3.0", ".nan"))
    write("world", "bad_huge_chamber.yaml",
          small + "chambers:\n  - {min: [-1e9, -1e9, -1e9], max: [1e9, 1e9, 1e9]}\n")
    write("world", "bad_yaml_syntax.yaml", "name: [unclosed\n")
    write("world", "bad_deep_nesting.yaml", "name: " + "[" * 500 + "]" * 500 + "\n")


# --- images (semantic fusion) ------------------------------------------------------------------
ENC = {"mono8": 0, "8UC1": 1, "mono16": 2, "16UC1": 3, "32FC1": 4, "rgb8": 5, "bgr8": 6,
       "rgba8": 7, "bgra8": 8, "8UC3": 9, "": 10, "64FC1": 11}


def image(h, w, step, enc, data, bigendian=0):
    return struct.pack("<IIIBBH", h, w, step, bigendian, ENC[enc], len(data)) + data


def info(w, h, fx=4.0, fy=4.0, cx=None, cy=None, d=(), model=0):
    cx = (w - 1) / 2.0 if cx is None else cx
    cy = (h - 1) / 2.0 if cy is None else cy
    return struct.pack("<IIdddd", w, h, fx, fy, cx, cy) + struct.pack("<B", len(d)) + \
        b"".join(struct.pack("<d", v) for v in d) + struct.pack("<B", model)


def image_seeds():
    clean("image")
    labels = bytes(i % 5 for i in range(16))
    depth16 = struct.pack("<16H", *[1000 + 20 * i for i in range(16)])
    depth32 = struct.pack("<16f", *[1.0 + 0.1 * (i % 4) if i != 5 else math.nan
                                    for i in range(16)])
    write("image", "labels_depth16", b"\0" + image(4, 4, 4, "mono8", labels) +
          image(4, 4, 8, "16UC1", depth16) + info(4, 4))
    write("image", "labels16_depth32_distorted", b"\0" +
          image(4, 4, 8, "mono16", struct.pack("<16H", *range(16))) +
          image(4, 4, 16, "32FC1", depth32) + info(4, 4, d=(0.1, -0.05, 0, 0, 0.01)))
    write("image", "colour_bgr8", b"\1" + image(4, 4, 12, "bgr8", bytes(range(48))) +
          image(4, 4, 8, "mono16", depth16) + info(4, 4))
    write("image", "padded_rows", b"\0" + image(2, 3, 8, "8UC1", bytes(16)) +
          image(2, 3, 12, "16UC1", bytes(24)) + info(3, 2))
    # the bad classes
    write("image", "short_data", b"\0" + image(4, 4, 4, "mono8", labels[:10]) +
          image(4, 4, 8, "16UC1", depth16) + info(4, 4))
    write("image", "lying_step", b"\0" + image(4, 4, 2, "mono8", labels) +
          image(4, 4, 8, "16UC1", depth16) + info(4, 4))
    write("image", "unknown_encoding", b"\0" + image(4, 4, 12, "8UC3", bytes(48)) +
          image(4, 4, 8, "64FC1", depth16) + info(4, 4))
    write("image", "big_endian_depth", b"\0" + image(4, 4, 4, "mono8", labels) +
          image(4, 4, 8, "16UC1", depth16, bigendian=1) + info(4, 4))
    write("image", "zero_focal", b"\0" + image(4, 4, 4, "mono8", labels) +
          image(4, 4, 8, "16UC1", depth16) + info(4, 4, fx=0.0))
    write("image", "size_mismatch", b"\0" + image(4, 4, 4, "mono8", labels) +
          image(2, 2, 4, "16UC1", depth16[:8]) + info(4, 4))
    write("image", "garbage", bytes((i * 17 + 2) % 256 for i in range(80)))


if __name__ == "__main__":
    cloud_seeds()
    pcd_seeds()
    ply_seeds()
    bin_seeds()
    tsdf_seeds()
    elevation_seeds()
    world_seeds()
    image_seeds()
