#!/usr/bin/env python3
"""Fault test of the real nodes (node_faults.test): elevation_mapping_node,
semantic_fusion_node, trav_tsdf_node, graph_planner_node and graph_handoff_node, each started from
its launch file with the shipped config. Each node gets, in turn:
  1. the malformed classes (data shorter or longer than the header says, a lying
     row_step, missing or mistyped fields, big-endian data; images with short data, a lying step,
     unknown encodings, a zero focal length, mismatched sizes; grids with wrong layer sizes;
     block arrays of another geometry or with short blocks; graphs with dangling edges,
     duplicate ids, a zero quaternion): its /diagnostics must count each one as a drop, and
     nothing of it may be processed;
  2. ~mutations (seeded by ~seed) random byte-level mutations of a valid message (bit flips,
     interesting bytes and 32-bit values, deleted and inserted bytes, after the header so the
     frame and stamp stay valid; mutations that no longer deserialize are skipped): every
     message it received must be counted as processed or dropped, and it must still be alive;
  3. a valid message, which it must still process.
Messages go out in batches smaller than each subscriber's queue, the next batch after the node's
diagnostics show the last one received, so no message is lost in a queue."""
import io
import math
import random
import struct
import time
import unittest

import rosnode
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TransformStamped
from marsupial_explorer.msg import (GraphEdge, GraphNode, TraversabilityGrid, VoxelBlock,
                                    VoxelBlockArray)
from marsupial_explorer.srv import Colocalize, HandoffGraph, HandoffGraphRequest
from sensor_msgs.msg import CameraInfo, Image, PointCloud2, PointField
from tf2_msgs.msg import TFMessage

F32, F64, U8 = PointField.FLOAT32, PointField.FLOAT64, PointField.UINT8


# --- messages ------------------------------------------------------------------------------------
def cloud_msg(frame, stamp, points, names=("x", "y", "z", "intensity")):
    """An unorganised float32 cloud of `points` (tuples as long as `names`)."""
    m = PointCloud2()
    m.header.frame_id = frame
    m.header.stamp = stamp
    m.height, m.width = 1, len(points)
    m.fields = [PointField(name=n, offset=4 * i, datatype=F32, count=1) for i, n in enumerate(names)]
    m.point_step = 4 * len(names)
    m.row_step = m.point_step * m.width
    m.is_bigendian, m.is_dense = False, False
    m.data = b"".join(struct.pack("<%df" % len(names), *p) for p in points)
    return m


def ground_points():
    """A 10 x 10 patch of floor 0.5 m below the LiDAR (on the ground of base_link), 1-3 m ahead."""
    return [(1.0 + 0.2 * i, -1.0 + 0.2 * j, -0.5, 10.0) for i in range(10) for j in range(10)]


def wall_points():
    """A 10 x 10 wall 3 m ahead of the LiDAR, in its frame."""
    return [(3.0, -1.0 + 0.2 * i, -0.4 + 0.1 * j, 5.0) for i in range(10) for j in range(10)]


def malformed_clouds(base):
    """The PointCloud2 classes every node must refuse, from a valid cloud `base`."""
    out = []

    def variant(name, change):
        m = PointCloud2()
        m.deserialize(serialize(base))
        change(m)
        out.append((name, m))

    variant("data shorter than width x point_step", lambda m: setattr(m, "data", m.data[:-7]))
    variant("data longer than width x point_step", lambda m: setattr(m, "data", m.data + b"\0" * 16))
    variant("width lies", lambda m: setattr(m, "width", m.width * 50))
    variant("row_step lies", lambda m: setattr(m, "row_step", m.point_step))
    variant("no z field", lambda m: setattr(m, "fields", [f for f in m.fields if f.name != "z"]))
    variant("x is uint8", lambda m: setattr(m.fields[0], "datatype", U8))
    variant("field beyond point_step", lambda m: setattr(m.fields[2], "offset", m.point_step - 2))
    variant("big-endian", lambda m: setattr(m, "is_bigendian", True))
    variant("empty data", lambda m: setattr(m, "data", b""))
    return out


def image_msg(frame, stamp, h, w, encoding, step, data):
    m = Image()
    m.header.frame_id, m.header.stamp = frame, stamp
    m.height, m.width, m.encoding, m.step, m.is_bigendian = h, w, encoding, step, 0
    m.data = data
    return m


IMG_H, IMG_W = 12, 16


def image_set(stamp):
    """A valid (labels, depth, camera_info): every pixel class 3 (optimal), depth 3 m."""
    labels = image_msg("camera", stamp, IMG_H, IMG_W, "mono8", IMG_W, bytes([3]) * (IMG_H * IMG_W))
    depth = image_msg("camera", stamp, IMG_H, IMG_W, "16UC1", 2 * IMG_W,
                      struct.pack("<%dH" % (IMG_H * IMG_W), *([3000] * (IMG_H * IMG_W))))
    info = CameraInfo()
    info.header.frame_id, info.header.stamp = "camera", stamp
    info.height, info.width = IMG_H, IMG_W
    info.K = [10.0, 0.0, (IMG_W - 1) / 2.0, 0.0, 10.0, (IMG_H - 1) / 2.0, 0.0, 0.0, 1.0]
    info.D, info.distortion_model = [], "plumb_bob"
    return [labels, depth, info]


def malformed_image_sets(stamp_of):
    out = []

    def variant(name, k, change):
        s = image_set(stamp_of(len(out)))
        change(s[k])
        out.append((name, s))

    variant("labels shorter than step x height", 0, lambda m: setattr(m, "data", m.data[:-5]))
    variant("labels step < width", 0, lambda m: setattr(m, "step", 3))
    variant("labels of an unknown encoding", 0, lambda m: setattr(m, "encoding", "8UC3"))
    variant("depth shorter than step x height", 1, lambda m: setattr(m, "data", m.data[:10]))
    variant("depth of an unknown encoding", 1, lambda m: setattr(m, "encoding", "64FC1"))
    variant("big-endian depth", 1, lambda m: setattr(m, "is_bigendian", 1))
    variant("depth of another size", 1, lambda m: setattr(m, "width", IMG_W - 1))
    variant("zero focal length", 2, lambda m: setattr(m, "K", [0.0] * 9))
    variant("camera_info of another size", 2, lambda m: setattr(m, "width", 640))
    return out


def grid_msg(frame="map"):
    g = TraversabilityGrid()
    g.header.frame_id = frame
    g.header.stamp = rospy.Time.now()
    g.resolution_m, g.size_x, g.size_y = 0.1, 8, 8
    g.origin.x, g.origin.y = -0.4, -0.4
    n = 64
    g.elevation, g.variance = [0.0] * n, [1e-4] * n
    g.slope_rad, g.roughness_m, g.step_m, g.risk = [0.0] * n, [0.0] * n, [0.0] * n, [0.0] * n
    g.traversability = [1.0] * n
    return g


def malformed_grids():
    out = []

    def variant(name, change):
        g = grid_msg()
        change(g)
        out.append((name, g))

    variant("elevation layer too short", lambda g: setattr(g, "elevation", g.elevation[:-1]))
    variant("traversability layer too long", lambda g: setattr(g, "traversability",
                                                              g.traversability + [1.0]))
    variant("size beyond the limit", lambda g: setattr(g, "size_x", 40000))
    variant("zero resolution", lambda g: setattr(g, "resolution_m", 0.0))
    variant("NaN origin", lambda g: setattr(g.origin, "x", float("nan")))
    variant("another frame", lambda g: setattr(g.header, "frame_id", "elsewhere"))
    return out


VOXEL = struct.Struct("<ffff")


def block(index, distance=0.05, weight=1.0, trav=0.8):
    b = VoxelBlock()
    b.index_x, b.index_y, b.index_z = index
    b.data = VOXEL.pack(distance, weight, trav, 1.0) * 512
    return b


def blocks_msg(blocks, frame="map", voxel=0.1, n=8, full_map=False):
    a = VoxelBlockArray()
    a.header.frame_id, a.header.stamp = frame, rospy.Time.now()
    a.voxel_size_m, a.voxels_per_side, a.full_map = voxel, n, full_map
    a.blocks = blocks
    return a


def malformed_block_arrays():
    short = block((0, 0, 0))
    short.data = short.data[:100]
    return [("another frame", blocks_msg([block((0, 0, 0))], frame="elsewhere")),
            ("another voxel size", blocks_msg([block((0, 0, 0))], voxel=0.2)),
            ("a full map of another voxel size", blocks_msg([block((0, 0, 0))], voxel=0.2,
                                                            full_map=True)),
            ("16 voxels per side", blocks_msg([block((0, 0, 0))], n=16)),
            ("a short block", blocks_msg([short]))]


def handoff_request(hid):
    r = HandoffGraphRequest()
    r.id = hid
    r.graph.header.frame_id = "map"
    r.graph.level = 3  # UNIFIED
    for i in range(5):
        n = GraphNode()
        n.id = 100 + i
        n.position.x, n.position.y, n.position.z = float(i), 0.5 * i, 0.6
        n.is_frontier = i >= 3
        r.graph.nodes.append(n)
        if i > 0:
            r.graph.edges.append(GraphEdge(from_id=99 + i, to_id=100 + i, length_m=1.1))
    r.deployment.header.frame_id = "map"
    r.deployment.id = 1
    r.deployment.pose.position.x = 2.0
    r.deployment.pose.orientation.w = 1.0
    r.deployment.frontier_ids = [103, 104]
    r.map_bytes = 4000000
    return r


def malformed_handoffs(first_id):
    out = []

    def variant(name, change):
        r = handoff_request(first_id + len(out))
        change(r)
        out.append((name, r))

    variant("dangling edge", lambda r: setattr(r.graph.edges[0], "to_id", 999))
    variant("duplicate node id", lambda r: setattr(r.graph.nodes[1], "id", 100))
    variant("duplicate edge", lambda r: r.graph.edges.append(r.graph.edges[0]))
    variant("zero quaternion", lambda r: setattr(r.deployment.pose.orientation, "w", 0.0))
    variant("NaN node position", lambda r: setattr(r.graph.nodes[2].position, "x", math.nan))
    variant("not a unified graph", lambda r: setattr(r.graph, "level", 0))
    variant("unknown level", lambda r: setattr(r.graph, "level", 200))
    variant("another frame", lambda r: setattr(r.graph.header, "frame_id", "elsewhere"))
    variant("zone frontier not in the graph", lambda r: setattr(r.deployment, "frontier_ids",
                                                                [555]))
    variant("no frontier", lambda r: [setattr(n, "is_frontier", False) for n in r.graph.nodes])
    return out


# --- byte-level mutation -------------------------------------------------------------------------
def serialize(msg):
    buf = io.BytesIO()
    msg.serialize(buf)
    return buf.getvalue()


INTERESTING_U32 = [0, 1, 2, 3, 4, 7, 8, 12, 16, 255, 256, 0x7FFF, 0xFFFF, 0x7FFFFFFF,
                   0x80000000, 0xFFFFFFFE, 0xFFFFFFFF]


def mutate(msg, rng, keep):
    """A copy of `msg` with 1-4 byte-level edits after its first `keep` serialized bytes (half of
    them among the 128 bytes after those, where the sizes and layout are), that still
    deserializes; None when 50 attempts all broke the wire format."""
    original = serialize(msg)
    for _ in range(50):
        b = bytearray(original)
        for _ in range(rng.randint(1, 4)):
            if len(b) <= keep:
                break
            # half the edits in the first 128 bytes after the header: sizes, fields, encodings
            end = min(len(b), keep + 128) if rng.random() < 0.5 else len(b)
            pos = rng.randrange(keep, end)
            op = rng.randrange(6)
            if op == 0:
                b[pos] ^= 1 << rng.randrange(8)
            elif op == 1:
                b[pos] = rng.choice([0, 1, 0x7F, 0x80, 0xFF])
            elif op in (2, 3):
                v = rng.choice(INTERESTING_U32) if op == 2 else rng.getrandbits(32)
                w = struct.pack("<I", v)[:len(b) - pos]
                b[pos:pos + len(w)] = w
            elif op == 4:
                del b[pos:pos + rng.randint(1, 16)]
            else:
                b[pos:pos] = bytes(rng.getrandbits(8) for _ in range(rng.randint(1, 16)))
        out = type(msg)()
        try:
            out.deserialize(bytes(b))
            serialize(out)
        except Exception:  # genpy raises struct, value and unicode errors alike
            continue
        return out
    return None


def header_bytes(msg):
    """Serialized bytes of the message's header (kept intact: frame and stamp stay valid)."""
    return len(serialize(msg.header)) if hasattr(msg, "header") else 0


# --- the test ------------------------------------------------------------------------------------
class Diagnostics(object):
    """The latest key-value pairs of each node's /diagnostics status, by node name prefix."""

    def __init__(self):
        self.latest = {}
        self.sub = rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_array, queue_size=50)

    def on_array(self, msg):
        for s in msg.status:
            self.latest[s.name.split(":")[0]] = (time.time(), {kv.key: kv.value for kv in s.values})

    def values(self, node, newer_than=0.0):
        t, v = self.latest.get(node, (0.0, None))
        return v if t > newer_than else None


def num(values, key):
    """A counter; one a node has not published yet (a drop reason never seen) is 0."""
    return float(values.get(key, "0"))


class NodeFaults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rng = random.Random(rospy.get_param("~seed", 21))
        cls.mutations = rospy.get_param("~mutations", 200)
        cls.diag = Diagnostics()
        cls.tf_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        cls.transforms = []
        cls.add_tf("map", "odom", (0, 0, 0), (0, 0, 0, 1))
        cls.add_tf("odom", "base_link", (0, 0, 0), (0, 0, 0, 1))
        cls.add_tf("base_link", "lidar", (0, 0, 0.5), (0, 0, 0, 1))
        # optical frame: z forward (base x), x right (-base y), y down (-base z)
        cls.add_tf("base_link", "camera", (0, 0, 0.5), (-0.5, 0.5, -0.5, 0.5))
        cls.add_tf("aerial/odom", "aerial/lidar", (0, 0, 0), (0, 0, 0, 1))
        cls.pubs = {}
        cls.outputs = {"semantic": 0}
        rospy.Subscriber("/fs/points_traversability", PointCloud2, cls.on_semantic_output,
                         queue_size=100)
        time.sleep(1.0)

    @classmethod
    def on_semantic_output(cls, msg):
        cls.outputs["semantic"] += 1

    @classmethod
    def add_tf(cls, parent, child, t, q):
        tf = TransformStamped()
        tf.header.stamp = rospy.Time.now()
        tf.header.frame_id, tf.child_frame_id = parent, child
        tf.transform.translation.x, tf.transform.translation.y, tf.transform.translation.z = t
        r = tf.transform.rotation
        r.x, r.y, r.z, r.w = q
        cls.transforms.append(tf)
        cls.tf_pub.publish(TFMessage(transforms=cls.transforms))

    # helpers
    def pub(self, topic, cls):
        if topic not in self.pubs:
            p = rospy.Publisher(topic, cls, queue_size=100)
            deadline = time.time() + 30.0
            while p.get_num_connections() == 0 and time.time() < deadline:
                time.sleep(0.05)
            self.assertGreater(p.get_num_connections(), 0, "nobody subscribes " + topic)
            time.sleep(0.3)  # the connection's header exchange
            self.pubs[topic] = p
        return self.pubs[topic]

    def wait_values(self, node, condition, what, timeout=20.0):
        """The node's first diagnostics, received after now, that satisfy condition."""
        start = time.time()
        while time.time() - start < timeout and not rospy.is_shutdown():
            v = self.diag.values(node, newer_than=start)
            if v is not None and condition(v):
                return v
            time.sleep(0.02)
        self.fail("%s: no diagnostics with %s within %.0f s (last: %s)" %
                  (node, what, timeout, self.diag.values(node)))

    def counters(self, node):
        return self.wait_values(node, lambda v: True, "any values")

    def assert_alive(self, node):
        self.assertTrue(rosnode.rosnode_ping(node, max_count=1, verbose=False), node + " is dead")

    def send_batched(self, topic, cls, msgs, node, received_key, batch):
        """Publishes msgs `batch` at a time; after each batch waits for the node's received count.
        Returns the counters after the last one."""
        p = self.pub(topic, cls)
        first = self.counters(node)
        self.assertIn(received_key, first, "%s publishes no %s" % (node, received_key))
        base = num(first, received_key)
        sent = 0
        v = None
        for i in range(0, len(msgs), batch):
            for m in msgs[i:i + batch]:
                p.publish(m)
                sent += 1
            target = base + sent
            v = self.wait_values(node, lambda v: num(v, received_key) >= target,
                                 "%s >= %d" % (received_key, target))
            self.assertEqual(num(v, received_key), target, "%s received more than was sent" % node)
        return v

    def mutants(self, valid, count):
        keep = header_bytes(valid)
        out = []
        while len(out) < count:
            m = mutate(valid, self.rng, keep)
            if m is not None:
                out.append(m)
        return out

    # --- the nodes -------------------------------------------------------------------------------
    def check_cloud_node(self, node, topic, valid_of, received, processed, drop_keys,
                         malformed_key):
        """A node with a cloud input and counters: received = processed + sum(drops)."""
        def total_drops(v):
            return sum(num(v, k) for k in drop_keys if k in v)

        before = self.counters(node)
        bad = malformed_clouds(valid_of())
        v = self.send_batched(topic, PointCloud2, [m for _, m in bad], node, received, 4)
        self.assertEqual(num(v, processed) - num(before, processed), 0,
                         "%s processed a malformed cloud" % node)
        self.assertEqual(num(v, malformed_key) - num(before, malformed_key), len(bad),
                         "%s did not count every malformed cloud as '%s': %s" %
                         (node, malformed_key, [n for n, _ in bad]))
        before = v
        mutants = self.mutants(valid_of(), self.mutations)
        v = self.send_batched(topic, PointCloud2, mutants, node, received, 4)
        got = num(v, received) - num(before, received)
        accounted = (num(v, processed) - num(before, processed)) + (total_drops(v) -
                                                                    total_drops(before))
        self.assertEqual(got, len(mutants))
        self.assertEqual(accounted, got, "%s: of %d mutated clouds %d are neither processed nor "
                         "counted as dropped (%s)" % (node, got, got - accounted, v))
        self.assertGreater(num(v, malformed_key) - num(before, malformed_key), 0,
                           "%s: no mutation was refused as malformed" % node)
        rospy.loginfo("%s: %d mutated clouds, %d processed, %d malformed", node, got,
                      num(v, processed) - num(before, processed),
                      num(v, malformed_key) - num(before, malformed_key))
        self.assert_alive(node)
        before = v
        v = self.send_batched(topic, PointCloud2, [valid_of()], node, received, 1)
        self.assertEqual(num(v, processed) - num(before, processed), 1,
                         "%s did not process a valid cloud after the faults" % node)

    def test_1_elevation_mapping(self):
        self.check_cloud_node(
            "/fe/elevation_mapping", "/fe/lidar/points",
            lambda: cloud_msg("lidar", rospy.Time(0), ground_points()),
            "clouds_received", "clouds_integrated",
            ["clouds_malformed", "clouds_dropped_tf", "clouds_dropped_queue"], "clouds_malformed")

    def test_2_trav_tsdf(self):
        node, topic = "/ft/trav_tsdf", "/ft/points_traversability"
        names = ("x", "y", "z", "traversability")
        valid = lambda: cloud_msg("lidar", rospy.Time(0), [p[:3] + (0.8,) for p in wall_points()],
                                  names)
        # use_traversability: true, so a cloud without it is malformed too.
        before = self.counters(node)
        v = self.send_batched(topic, PointCloud2,
                              [cloud_msg("lidar", rospy.Time(0), wall_points())], node,
                              "clouds_received", 1)
        self.assertEqual(num(v, "dropped: bad cloud") - num(before, "dropped: bad cloud"), 1)
        self.check_cloud_node(node, topic, valid, "clouds_received", "clouds_integrated",
                              ["dropped: bad cloud", "dropped: empty cloud", "dropped: missing TF"],
                              "dropped: bad cloud")

    def test_3_semantic_fusion(self):
        node = "/fs/semantic_fusion"
        topics = [("/fs/labels/image_raw", Image), ("/fs/depth/image_raw", Image),
                  ("/fs/color/camera_info", CameraInfo)]
        pubs = [self.pub(t, c) for t, c in topics]
        t0 = rospy.Time.now()
        counter = [0]

        def stamp(_=None):
            counter[0] += 1
            return t0 + rospy.Duration(0.1 * counter[0])

        def send_sets(sets):
            """Publishes image sets (distinct stamps) and a valid one after them (the synchronizer
            may hold a set until the next arrives); waits until all but that one were emitted."""
            sets = sets + [image_set(stamp())]
            base = num(self.counters(node), "image sets")
            for s in sets:
                for p, m in zip(pubs, s):
                    p.publish(m)
                time.sleep(0.03)
            target = base + len(sets) - 1
            v = self.wait_values(node, lambda v: num(v, "image sets") >= target,
                                 "image sets >= %d" % target)
            return v, sets[-1][0].header.stamp

        # 1. malformed image sets: each one dropped as a bad image set
        v0 = self.counters(node)
        bad = malformed_image_sets(lambda i: stamp())
        v, last = send_sets([s for _, s in bad])
        bad_sets = lambda v: num(v, "dropped: bad image set") - num(v0, "dropped: bad image set")
        v = self.wait_values(node, lambda v: bad_sets(v) >= len(bad), "%d bad image sets" % len(bad))
        self.assertIn(num(v, "image sets") - num(v0, "image sets"), (len(bad), len(bad) + 1))
        self.assertEqual(bad_sets(v), len(bad), "not every malformed image set was dropped: %s" % v)
        # 2. mutations of one message of a valid set
        v0 = v
        sets = []
        for i in range(self.mutations // 2):
            s = image_set(stamp())
            k = self.rng.randrange(3)
            m = mutate(s[k], self.rng, header_bytes(s[k]))
            if m is not None:
                s[k] = m
                sets.append(s)
        v, last = send_sets(sets)
        got = num(v, "image sets") - num(v0, "image sets")
        drops = sum(num(v, k) - num(v0, k) for k in ("dropped: bad image set",
                                                     "dropped: segmentation failed",
                                                     "dropped: missing TF") if k in v)
        self.assertGreaterEqual(got, len(sets))
        self.assertGreater(drops, 0, "no mutated image set was dropped: %s" % v)
        self.assertLessEqual(drops, got)
        rospy.loginfo("%s: %d mutated image sets, %d dropped", node, got, drops)
        self.assert_alive(node)
        # 3. clouds, stamped as a valid image set the node has processed (the one before the
        #    last it received): malformed, mutated, then a valid one that must come out on
        #    points_traversability.
        base = num(v, "image sets")
        settled = [image_set(stamp()), image_set(stamp())]
        for s in settled:
            for p, m in zip(pubs, s):
                p.publish(m)
            time.sleep(0.03)
        self.wait_values(node, lambda v: num(v, "image sets") >= base + 2,
                         "image sets >= %d" % (base + 2))
        last = settled[0][0].header.stamp
        received = "clouds"
        before = self.counters(node)
        out_before = self.outputs["semantic"]
        valid = lambda: cloud_msg("lidar", last, wall_points())
        bad = malformed_clouds(valid())
        v = self.send_batched("/fs/lidar/points", PointCloud2, [m for _, m in bad], node,
                              received, 4)
        self.assertEqual(num(v, "dropped: bad cloud") - num(before, "dropped: bad cloud"),
                         len(bad))
        time.sleep(0.5)
        self.assertEqual(self.outputs["semantic"], out_before, "a malformed cloud came out")
        before = v
        out_before = self.outputs["semantic"]
        mutants = self.mutants(valid(), self.mutations)
        v = self.send_batched("/fs/lidar/points", PointCloud2, mutants, node, received, 4)
        drop_keys = ("dropped: bad cloud", "dropped: missing TF", "dropped: image too old",
                     "dropped: no image yet")
        drops = sum(num(v, k) - num(before, k) for k in drop_keys if k in v)
        deadline = time.time() + 10.0
        while self.outputs["semantic"] - out_before + drops < len(mutants) and \
                time.time() < deadline:
            time.sleep(0.05)
        self.assertEqual(self.outputs["semantic"] - out_before + drops, len(mutants),
                         "of %d mutated clouds, %d came out and %d were counted as dropped" %
                         (len(mutants), self.outputs["semantic"] - out_before, drops))
        self.assertGreater(num(v, "dropped: bad cloud") - num(before, "dropped: bad cloud"), 0)
        self.assert_alive(node)
        out_before = self.outputs["semantic"]
        self.send_batched("/fs/lidar/points", PointCloud2, [valid()], node, received, 1)
        deadline = time.time() + 10.0
        while self.outputs["semantic"] == out_before and time.time() < deadline:
            time.sleep(0.05)
        self.assertEqual(self.outputs["semantic"], out_before + 1,
                         "a valid cloud after the faults did not come out")

    def test_4_graph_planner(self):
        node = "/fp/graph_planner"
        # grids: one at a time (the subscriber keeps one), each must be dropped
        grid_pub = self.pub("/fp/traversability_grid", TraversabilityGrid)
        for name, g in malformed_grids():
            before = num(self.counters(node), "grids_dropped")
            grid_pub.publish(g)
            self.wait_values(node, lambda v: num(v, "grids_dropped") == before + 1,
                             "grids_dropped == %d after a grid with %s" % (before + 1, name))
        before = self.counters(node)
        valid_grid = grid_msg()
        for m in self.mutants(valid_grid, self.mutations):
            grid_pub.publish(m)
            time.sleep(0.02)
        v = self.wait_values(node, lambda v: num(v, "grids_dropped") > num(before, "grids_dropped"),
                             "a mutated grid dropped")
        self.assert_alive(node)
        # voxel blocks: every update is applied or dropped
        def updates(v):
            return num(v, "block_updates") + num(v, "block_updates_dropped")

        blocks_topic = "/fp/tsdf_blocks"
        bad = malformed_block_arrays()
        before = self.counters(node)
        base = updates(before)
        p = self.pub(blocks_topic, VoxelBlockArray)
        for _, m in bad:
            p.publish(m)
        v = self.wait_values(node, lambda v: updates(v) >= base + len(bad), "all block updates")
        self.assertEqual(num(v, "block_updates_dropped") - num(before, "block_updates_dropped"),
                         len(bad), "not every malformed block array was dropped: %s" % v)
        self.assertEqual(num(v, "geometry_changes_refused") -
                         num(before, "geometry_changes_refused"), 1)
        # values out of their domain: dropped and counted, the update applied
        before = v
        p.publish(blocks_msg([block((1, 0, 0), distance=math.nan), block((2**30, 0, 0)),
                              block((2, 0, 0), trav=5.0)]))
        v = self.wait_values(node, lambda v: num(v, "block_updates") == num(before,
                                                                              "block_updates") + 1,
                             "the update with out-of-domain values applied")
        self.assertEqual(num(v, "voxels_dropped") - num(before, "voxels_dropped"), 512)
        self.assertEqual(num(v, "blocks_dropped") - num(before, "blocks_dropped"), 1)
        self.assertEqual(num(v, "traversability_dropped") - num(before, "traversability_dropped"),
                         512)
        before = v
        valid_blocks = blocks_msg([block((0, 0, 0)), block((0, 1, 0))])
        mutants = self.mutants(valid_blocks, self.mutations)
        base = updates(before)
        for i in range(0, len(mutants), 10):  # the subscriber keeps 20
            for m in mutants[i:i + 10]:
                p.publish(m)
            target = base + min(i + 10, len(mutants))
            v = self.wait_values(node, lambda v: updates(v) >= target, "%d updates" % target)
        self.assertEqual(updates(v) - base, len(mutants),
                         "block updates neither applied nor dropped: %s" % v)
        self.assertGreater(num(v, "block_updates_dropped") - num(before, "block_updates_dropped"),
                           0)
        rospy.loginfo("%s: %d mutated block arrays, %d applied, %d dropped", node, len(mutants),
                      num(v, "block_updates") - num(before, "block_updates"),
                      num(v, "block_updates_dropped") - num(before, "block_updates_dropped"))
        self.assert_alive(node)
        # still working: a pose, a valid map and grid, and the planner plans a cycle
        self.add_tf("map", "planner_base", (0, 0, 0), (0, 0, 0, 1))
        before = self.counters(node)
        p.publish(blocks_msg([block((x, y, -1), distance=0.5) for x in range(-2, 2)
                              for y in range(-2, 2)], full_map=True))
        grid_pub.publish(grid_msg())
        v = self.wait_values(node, lambda v: num(v, "cycles") > num(before, "cycles"),
                             "a planning cycle on valid input", timeout=30.0)
        self.assertEqual(num(v, "grids_dropped"), num(before, "grids_dropped"))

    def test_5_graph_handoff(self):
        node = "/fh/graph_handoff"
        rospy.wait_for_service("/fh/handoff_graph", 30.0)
        handoff = rospy.ServiceProxy("/fh/handoff_graph", HandoffGraph)
        colocalize = rospy.ServiceProxy("/fh/colocalize", Colocalize)
        # aerial scans: malformed ones dropped, the valid one kept
        self.check_scans(node)
        # graphs: each malformed one refused with a reason; mutations each answered
        before = self.counters(node)
        bad = malformed_handoffs(1000)
        for name, r in bad:
            res = handoff(r)
            self.assertFalse(res.accepted, "accepted a graph with " + name)
            self.assertTrue(res.message, "refused without a reason: " + name)
        valid = handoff_request(2000)
        answered = 0
        for m in self.mutants(valid, self.mutations):
            m.id = 3000 + answered  # a new id each: every one is validated, none is a repeat
            handoff(m)
            answered += 1
        v = self.wait_values(node, lambda v: num(v, "handoff_calls") >=
                             num(before, "handoff_calls") + len(bad) + answered, "all calls")
        self.assertEqual(num(v, "handoffs_refused") - num(before, "handoffs_refused") +
                         num(v, "handoffs_accepted") - num(before, "handoffs_accepted"),
                         len(bad) + answered)
        self.assertGreater(num(v, "handoffs_refused") - num(before, "handoffs_refused"), len(bad))
        rospy.loginfo("%s: %d mutated handoff requests, %d accepted, %d refused", node, answered,
                      num(v, "handoffs_accepted") - num(before, "handoffs_accepted"),
                      num(v, "handoffs_refused") - num(before, "handoffs_refused") - len(bad))
        self.assert_alive(node)
        res = handoff(valid)
        self.assertTrue(res.accepted, res.message)
        self.assertTrue(handoff(valid).accepted, "a repeated id is answered as the first time")
        # colocalize: a malformed ground scan is refused with the decoder's reason, quickly
        for name, m in malformed_clouds(cloud_msg("map", rospy.Time.now(), wall_points())):
            res = colocalize(m)
            self.assertFalse(res.success, name)
            self.assertIn("malformed", res.message, name)
        for m in self.mutants(cloud_msg("map", rospy.Time.now(), wall_points()), 50):
            self.assertFalse(colocalize(m).success)  # 100 points: too few to co-localize
        self.assert_alive(node)

    def check_scans(self, node):
        def handled(v):
            return num(v, "scans_accepted") + num(v, "scans_dropped")

        p = self.pub("/fh/lidar/points", PointCloud2)  # graph_handoff.launch: points:=lidar/points
        # Found by this test: the node counted a malformed scan only once per 5 s (the counter
        # was incremented inside a throttled ROS_WARN's arguments).
        valid = lambda: cloud_msg("aerial/lidar", rospy.Time(0), wall_points())
        for phase, msgs in (("malformed", [m for _, m in malformed_clouds(valid())]),
                            ("mutated", self.mutants(valid(), self.mutations)),
                            ("valid", [valid()])):
            before = self.counters(node)
            base = handled(before)
            for i in range(0, len(msgs), 2):  # the subscriber keeps 2
                for m in msgs[i:i + 2]:
                    p.publish(m)
                target = base + min(i + 2, len(msgs))
                v = self.wait_values(node, lambda v: handled(v) >= target,
                                     "%d scans handled" % target)
            self.assertEqual(handled(v) - base, len(msgs), "%s scans lost: %s" % (phase, v))
            accepted = num(v, "scans_accepted") - num(before, "scans_accepted")
            if phase == "malformed":
                self.assertEqual(accepted, 0)
            elif phase == "valid":
                self.assertEqual(accepted, 1)
                self.assertEqual(num(v, "aerial_scan_points"), 100)
            else:
                self.assertGreater(num(v, "scans_dropped") - num(before, "scans_dropped"), 0)
                rospy.loginfo("%s: %d mutated scans, %d accepted, %d dropped", node, len(msgs),
                              accepted, num(v, "scans_dropped") - num(before, "scans_dropped"))
        self.assert_alive(node)


if __name__ == "__main__":
    rospy.init_node("test_node_faults")
    rostest.rosrun("marsupial_explorer", "node_faults", NodeFaults)
