#!/usr/bin/env python3
"""Writes the fuzz seed corpus (tests/fuzz/corpus/<target>/): small valid inputs of each format,
plus the hostile ones from issue 13, so the fuzzers start from the structure and not from zero.
Deterministic; rerun after a format change: python3 tests/fuzz/make_seeds.py"""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def write(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


# --- PCD -----------------------------------------------------------------------------------------
def pcd_header(fields, sizes, types, counts, n, data):
    return ("# .PCD v0.7\nVERSION 0.7\nFIELDS %s\nSIZE %s\nTYPE %s\nCOUNT %s\nWIDTH %d\nHEIGHT 1\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA %s\n" % (fields, sizes, types, counts, n, n, data)).encode()


def lzf_literals(raw):  # valid LZF made of literal runs only
    out = bytearray()
    for i in range(0, len(raw), 32):
        chunk = raw[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


pts = [(0.5 * i, -1.0 + 0.25 * i, 0.1 * (i % 3)) for i in range(6)]
write("pcd", "ascii.pcd", pcd_header("x y z", "4 4 4", "F F F", "1 1 1", len(pts), "ascii") +
      "".join("%g %g %g\n" % p for p in pts).encode())
write("pcd", "binary.pcd", pcd_header("x y z", "4 4 4", "F F F", "1 1 1", len(pts), "binary") +
      b"".join(struct.pack("<fff", *p) for p in pts))
raw = b"".join(struct.pack("<%df" % len(pts), *[p[a] for p in pts]) for a in range(3))
comp = lzf_literals(raw)
write("pcd", "compressed.pcd", pcd_header("x y z", "4 4 4", "F F F", "1 1 1", len(pts), "binary_compressed") +
      struct.pack("<II", len(comp), len(raw)) + comp)
# short back-reference: "abcabcabc" = literal "abc" + copy 6 from 3 back
write("pcd", "compressed_ref.pcd", pcd_header("x y z", "1 1 1", "U U U", "1 1 1", 3, "binary_compressed") +
      struct.pack("<II", 6, 9) + bytes([2]) + b"abc" + bytes([(4 << 5) | 0, 2]))
write("pcd", "mixed_types.pcd", pcd_header("x rgb y z", "8 4 2 1", "F U I U", "1 1 1 1", 2, "binary") +
      struct.pack("<dIhB", 1.5, 0xFFFFFF, -3, 7) * 2)
write("pcd", "hostile_1e14.pcd", pcd_header("x y z", "4 4 4", "F F F", "1 1 1", 10**14, "binary") + b"\0" * 24)
write("pcd", "hostile_abc.pcd", pcd_header("x y z", "4 4 4", "F F F", "1 1 1", 2, "ascii") + b"1 2 3\n4 abc 6\n")

# --- LZF -----------------------------------------------------------------------------------------
write("lzf", "literals", bytes([0, 96]) + lzf_literals(bytes(range(96))))
write("lzf", "backref", bytes([0, 9]) + bytes([2]) + b"abc" + bytes([(4 << 5) | 0, 2]))
write("lzf", "long_ref", bytes([1, 4]) + bytes([0, ord("a"), 7 << 5, 10, 0]))  # 'a' then 19 copies: 20 bytes

# --- OctoMap -------------------------------------------------------------------------------------
def bt(res, body, nodes):
    return ("# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line as it is!)\n"
            "#\nid OcTree\nsize %d\nres %g\ndata\n" % (nodes, res)).encode() + body


def chain(depth):  # one inner node per level down to `depth`, then one occupied leaf
    out = b""
    for _ in range(depth):
        out += bytes([0x03, 0x00])  # child 0 inner
    return out + bytes([0x02, 0x00])  # child 0 occupied leaf


write("octree", "leaf.bt", bt(0.1, bytes([0x02, 0x00]), 2))
write("octree", "chain15.bt", bt(0.05, chain(15), 17))
write("octree", "mixed.bt", bt(0.2, bytes([0x0B, 0x00]) + bytes([0x06, 0x00]), 5))  # root: 0 inner, 1 free; inner: 0 free, 1 occ
write("octree", "garbage_body.bt", bt(0.1, bytes((i * 37 + 11) & 0xFF for i in range(256)), 100))
write("octree", "data_only.bin", bytes([0x03, 0x00, 0x09, 0x00]))
# map/octomap payloads for the adaptive controller's near-ground decoder (no header): a chain to
# one occupied + one free voxel at key (32768, 32768, 32768) = the band's origin, a pruned
# occupied leaf at depth 1 (a box), and the octree target's mixed body.
write("near_ground", "band_voxel.bin",
      bytes([0x00, 0xC0]) + bytes([0x03, 0x00]) * 14 + bytes([0x06, 0x00]))
write("near_ground", "pruned_box.bin", bytes([0x00, 0x80]))
write("near_ground", "mixed.bin", bytes([0x0B, 0x00]) + bytes([0x06, 0x00]))
ot = ("# Octomap OcTree file\n# (feel free to add / change comments, but leave the first line as it is!)\n"
      "#\nid OcTree\nsize 2\nres 0.1\ndata\n").encode() + struct.pack("<fB", 0.4, 0x01) + struct.pack("<fB", 0.85, 0)
write("octree", "full.ot", ot)

# --- Livox Mid-360 -------------------------------------------------------------------------------
def livox(data_type, samples, ts, cnt, time_type=0, interval=950):
    size = {0: 24, 1: 14, 2: 8, 3: 10}[data_type]
    body = b"".join(samples)
    n = len(samples)
    hdr = bytearray(36)
    hdr[0] = 0
    struct.pack_into("<HHHHBBB", hdr, 1, 36 + n * size, interval, n, cnt, 0, data_type, time_type)
    struct.pack_into("<Q", hdr, 28, ts)
    crc = zlib.crc32(bytes(hdr[28:]) + body) & 0xFFFFFFFF
    struct.pack_into("<I", hdr, 24, crc)
    return bytes(hdr) + body


def record(pkt, step=10):
    return struct.pack("<HH", len(pkt), step) + pkt


cart = [struct.pack("<iiiBB", 3000 + i, -1500, 250, i, 0) for i in range(8)]
low = [struct.pack("<hhhBB", 300, -150 + i, 25, i, 0) for i in range(8)]
sph = [struct.pack("<IHHBB", 4000, 9000, 100 * i, 10, 0) for i in range(8)]
imu = [struct.pack("<6f", 0.01, -0.02, 0.03, 0.0, 0.0, 1.0)]
stream = b"".join(record(livox(1, cart, 10**9 + k * 5 * 10**6, k)) for k in range(30))
write("livox", "stream_cartesian", stream)
write("livox", "types", record(livox(2, low, 10**9, 0)) + record(livox(3, sph, 10**9 + 10**6, 1)) + record(livox(0, imu, 10**9, 2)))
write("livox", "swapped_wrap", b"".join(record(livox(1, cart, 10**9 + k * 10**6, c)) for k, c in enumerate([65534, 0, 65535, 1, 2])))
write("livox", "clock_reset", b"".join(record(livox(1, cart, t, k)) for k, t in
                                       enumerate([10 * 10**9, 10 * 10**9 + 10**6, 3600 * 10**9, 7 * 10**9, 7 * 10**9 + 10**6])))
write("livox", "time_type", record(livox(1, cart, 5 * 10**9, 0, 0)) + record(livox(1, cart, 1765 * 10**15, 1, 1)))
write("livox", "one_timestamp", b"".join(record(livox(1, cart, 42 * 10**9, k, interval=0), step=1) for k in range(40)))


# --- Serial drive frames -------------------------------------------------------------------------
def crc16(data, crc=0xFFFF):
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def frame(t, seq, left, right, flags):
    body = bytes([t, 11]) + struct.pack("<HffB", seq, left, right, flags)
    return bytes([0xA5, 0x5A]) + body + struct.pack("<H", crc16(body))


write("serial", "feedback", bytes([1]) + frame(0x81, 1, 2.0, 3.0, 0) + frame(0x81, 2, -1.0, 1.0, 1))
write("serial", "noise_then_frames", bytes([5, 0x00, 0xA5, 0x13, 0xA5, 0x5A, 200]) + frame(0x01, 7, 0.5, 0.5, 1) + b"\xA5\x5A\x81\x0b" + frame(0x81, 8, 1.0, 1.0, 0))
write("serial", "nan_speed", bytes([3]) + frame(0x81, 3, float("nan"), 1.0, 0))


# --- MCAP (what `peral record` writes and other writers may) -------------------------------------
MCAP_MAGIC = b"\x89MCAP0\r\n"


def mrec(op, body):
    return bytes([op]) + struct.pack("<Q", len(body)) + body


def mstr(s):
    b = s.encode() if isinstance(s, str) else s
    return struct.pack("<I", len(b)) + b


def mmap(d):
    body = b"".join(mstr(k) + mstr(v) for k, v in d.items())
    return struct.pack("<I", len(body)) + body


def mcap_file(records_, chunked=False, crc=True):
    head = MCAP_MAGIC + mrec(0x01, mstr("ros2") + mstr("peral"))
    data = b"".join(records_)
    if chunked:
        c = zlib.crc32(data) & 0xFFFFFFFF if crc else 0
        data = mrec(0x06, struct.pack("<QQQI", 0, 10, len(data), c) + mstr("") + struct.pack("<Q", len(data)) + data)
    body = head + data + mrec(0x0F, struct.pack("<I", 0))
    summary_start = len(body)
    n_msgs = sum(1 for r in records_ if r[0] == 0x05)
    stats = mrec(0x0B, struct.pack("<QHIIIIQQI", n_msgs, 2, 2, 0, 0, 1 if chunked else 0, 0, 10, 0))
    footer_head = bytes([0x02]) + struct.pack("<Q", 20) + struct.pack("<QQ", summary_start, 0)
    rest = stats + footer_head
    fcrc = zlib.crc32(rest) & 0xFFFFFFFF
    return body + rest + struct.pack("<I", fcrc) + MCAP_MAGIC


def twist(vx, wz):
    return b"\x00\x01\x00\x00" + struct.pack("<6d", vx, 0, 0, 0, 0, wz)


schema_pc = mrec(0x03, struct.pack("<H", 1) + mstr("sensor_msgs/msg/PointCloud2") + mstr("ros2msg") + mstr("uint32 height\n"))
schema_tw = mrec(0x03, struct.pack("<H", 2) + mstr("geometry_msgs/msg/Twist") + mstr("ros2msg") + mstr("Vector3 linear\n"))
chan_pc = mrec(0x04, struct.pack("<HH", 1, 1) + mstr("/lidar/raw") + mstr("cdr") + mmap({"offered_qos_profiles": ""}))
chan_tw = mrec(0x04, struct.pack("<HH", 2, 2) + mstr("/cmd/manual") + mstr("cdr") + mmap({}))


def mmsg(ch, seq, t, payload):
    return mrec(0x05, struct.pack("<HIQQ", ch, seq, t, t) + payload)


# PointCloud2 payloads come from cloud() below; the files are written at the end.


# --- PointCloud2 as CDR (what a DDS participant sends) -------------------------------------------
class Cdr:
    def __init__(self):
        self.b = bytearray(b"\x00\x01\x00\x00")  # CDR little endian encapsulation

    def align(self, n):
        while (len(self.b) - 4) % n:
            self.b.append(0)

    def u8(self, v):
        self.b.append(v & 0xFF)

    def u32(self, v):
        self.align(4)
        self.b += struct.pack("<I", v & 0xFFFFFFFF)

    def string(self, s):
        self.u32(len(s) + 1)
        self.b += s.encode() + b"\0"


def cloud(points, offsets=(0, 4, 8, 12, 16), step=20, frame_id="lidar", height=1):
    c = Cdr()
    c.u32(1); c.u32(2)  # stamp
    c.string(frame_id)
    c.u32(height); c.u32(len(points))
    names = ["x", "y", "z", "intensity", "t"]
    c.u32(len(names))
    for name, off in zip(names, offsets):
        c.string(name); c.u32(off); c.u8(7); c.u32(1)
    c.u8(0)  # is_bigendian
    c.u32(step); c.u32(step * len(points))
    data = b"".join(struct.pack("<5f", *p) for p in points)
    c.u32(len(data)); c.b += data
    c.u8(1)  # is_dense
    return bytes(c.b)


cp = [(1.0 + i, 2.0, 3.0, 4.0, 0.001 * i) for i in range(4)]
write("cloud_view", "packed", cloud(cp))
write("cloud_view", "empty", cloud([]))
write("cloud_view", "offset_0x80000000", cloud(cp, offsets=(0x80000000, 4, 8, 12, 16)))
write("cloud_view", "offset_0xFFFFFFF0", cloud(cp, offsets=(0, 0xFFFFFFF0, 8, 12, 16)))
write("cloud_view", "strided", cloud(cp, offsets=(16, 12, 8, 4, 0)))
# MCAP files (need cloud() above)
recs = [schema_pc, schema_tw, chan_pc, chan_tw, mmsg(1, 0, 1, cloud(cp)), mmsg(2, 1, 2, twist(0.2, 0.1)),
        mmsg(1, 2, 3, cloud(cp, offsets=(0x80000000, 4, 8, 12, 16)))]
write("mcap", "plain.mcap", mcap_file(recs))
write("mcap", "chunked.mcap", mcap_file(recs, chunked=True))
write("mcap", "chunk_no_crc.mcap", mcap_file(recs, chunked=True, crc=False))
write("mcap", "truncated.mcap", mcap_file(recs)[:400])
write("mcap", "bad_cdr.mcap", mcap_file([schema_tw, chan_tw, mmsg(2, 0, 1, b"\x00\x01\x00\x00\x01")]))

# --- Station HTTP requests (first byte: chunk size) ------------------------------------------------
write("http", "get", b"\x07GET /api/state?token=abc HTTP/1.1\r\nHost: robot\r\nCookie: a=1; peral_token=xyz\r\n\r\n")
write("http", "pipelined", b"\x05GET /a HTTP/1.1\r\n\r\nGET /b HTTP/1.0\r\nConnection: keep-alive\r\n\r\n")
write("http", "teleop", b"\x10POST /api/teleop?v=0.25 HTTP/1.1\r\nContent-Length: 14\r\nAuthorization: Bearer secret-token\r\n\r\nv=0.5&w=-1.5e0")
write("http", "bad", b"\x01\r\n\r\nGET /%zz/../x HTTP/1.1\r\nA: b\r\n folded\r\nTransfer-Encoding: chunked\r\n\r\n")

# --- World meshes (first byte: bit 0 set = PLY, else OBJ) -----------------------------------------
write("mesh", "quad.obj", b"\x00# quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\nf -4 -3 -2\n")
write("mesh", "tex.obj", b"\x00v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1/1 2/1/1 3/1/1\n")
write("mesh", "huge.obj", b"\x00v 3e38 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 99999999999 1 2\n")
write("mesh", "tri.ply", b"\x01ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      b"element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
write("mesh", "hostile.ply", b"\x01ply\nformat ascii 1.0\nelement vertex -1\nelement face 2000000000\nend_header\n0 0 0\n2000000000 0 1 2\n")

# --- Host configs ----------------------------------------------------------------------------------
write("yaml", "host.yaml", "host: {name: r, domain_id: 3, clock: sim, pace: 1.5, clock_period: 0.1, seed: 7,\n"
      "       on_failure: stop, dds: {enabled: false, localhost_only: true, peers: [10.0.0.2]}, profile: true}\n"
      "components:\n  - name: a\n    type: fuzz\n    params: {rate: 20, count: 4, on: false, path: p, mode: b,\n"
      "             list: [0.5, 2], big: 12345678901, map: {x: 1}, need: here}\n    remaps: {a: b}\n"
      "  - {name: b, type: fuzz, enabled: false}\n")
write("yaml", "bad_values.yaml", "host: {pace: -3, clock_period: .nan}\ncomponents:\n  - {name: a, type: fuzz, params: {rate: 1e12, need: x}}\n")
write("yaml", "duplicates.yaml", "host: {name: a}\nhost: {name: b}\ncomponents:\n  - name: a\n    type: fuzz\n    params:\n      rate: 5\n      rate: 6\n")
write("yaml", "anchors.yaml", "x: &a [1, 2, 3]\ncomponents:\n  - {name: a, type: fuzz, params: {list: *a, need: *a, mode: [a]}}\n")
write("yaml", "keys.yaml", "components:\n  - name: a\n    type: fuzz\n    params:\n      ? [1, 2]\n      : 3\n      need: .inf\n      count: 1e3\n")

bomb = "a: &l0 [x, x, x, x, x, x, x, x, x, x]\n"
for i in range(1, 9):
    bomb += "l%d: &l%d [%s]\n" % (i, i, ", ".join(["*l%d" % (i - 1)] * 10))
write("yaml", "alias_bomb.yaml", bomb + "components: []\n")

# --- World files: the shipped worlds, plus the values fuzz_world found -----------------------------
import glob
import shutil
for f in sorted(glob.glob(os.path.join(HERE, "..", "..", "config", "worlds", "*.yaml"))):
    os.makedirs(os.path.join(HERE, "corpus", "world"), exist_ok=True)
    shutil.copy(f, os.path.join(HERE, "corpus", "world", os.path.basename(f)))
room = "name: x\nfloor: {x: [-4.0, 4.0], y: [-3.0, 3.0]}\nobjects:\n"
write("world", "huge_center.yaml", room + "  - box: {center: [1e300, 0, 0], size: [1, 1, 1]}\n")
write("world", "nan_center.yaml", room + "  - box: {center: [.nan, 0, 0], size: [1, 1, 1]}\n")
write("world", "segments.yaml", room + "  - cylinder: {center: [0, 0], radius: 1, height: 1, segments: 1e12}\n"
      "  - cylinder: {center: [0, 0], radius: 1, height: 1, segments: 50000000}\n")
write("world", "mesh.yaml", room + "  - mesh: {file: meshes/trolley.obj, position: [1, 1, 0], yaw_deg: 15, scale: 2}\n")

print("seeds written to", os.path.join(HERE, "corpus"))
