#!/usr/bin/env python3
"""tsdf_restart.test: trav_tsdf_node (respawn="true", ~autosave_period_s 1) maps a wall from three
scans, autosaves, and is killed (SIGKILL) mid-mission; the respawned node must report the same number of
blocks before any new scan (restored from the autosave), send the full map to a new tsdf_blocks
subscriber, and integrate the next scan. Without respawn or without the reload it fails."""
import os
import signal
import struct
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TransformStamped
from marsupial_explorer.msg import VoxelBlockArray
from sensor_msgs.msg import PointCloud2, PointField
from tf2_msgs.msg import TFMessage

NODE = "/tr/trav_tsdf"


def wall_cloud(x):
    m = PointCloud2()
    m.header.frame_id = "lidar"
    m.header.stamp = rospy.Time(0)
    pts = [(x, -2.0 + 0.1 * i, -0.5 + 0.1 * j) for i in range(40) for j in range(20)]
    m.height, m.width = 1, len(pts)
    m.fields = [PointField(name=n, offset=4 * i, datatype=PointField.FLOAT32, count=1)
                for i, n in enumerate("xyz")]
    m.point_step, m.row_step = 12, 12 * len(pts)
    m.is_bigendian, m.is_dense = False, True
    m.data = b"".join(struct.pack("<3f", *p) for p in pts)
    return m


class TsdfRestart(unittest.TestCase):
    def setUp(self):
        self.diag = {}
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag, queue_size=20)
        tf = TransformStamped()
        tf.header.frame_id, tf.child_frame_id = "map", "lidar"
        tf.transform.rotation.w = 1.0
        self.tf_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        self.tf_pub.publish(TFMessage(transforms=[tf]))
        self.pub = rospy.Publisher("/tr/lidar/points", PointCloud2, queue_size=10)

    def on_diag(self, msg):
        for s in msg.status:
            if s.name.startswith(NODE + ":"):
                self.diag = dict({kv.key: float(kv.value) for kv in s.values}, t=time.time())

    def wait(self, condition, what, timeout=30.0):
        start = time.time()
        while time.time() - start < timeout and not rospy.is_shutdown():
            d = self.diag
            if d and d["t"] > start and condition(d):
                return d
            time.sleep(0.05)
        self.fail("%s: not within %.0f s (last diagnostics: %s)" % (what, timeout, self.diag))

    def send(self, cloud):
        deadline = time.time() + 30.0
        while self.pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        self.pub.publish(cloud)

    def test_the_map_comes_back_after_a_kill(self):
        path = rospy.get_param("~autosave_path")
        self.addCleanup(lambda: os.path.exists(path) and os.remove(path))
        self.wait(lambda d: True, "first diagnostics")
        time.sleep(0.5)  # the publisher's connection
        for i, x in enumerate((3.0, 3.5, 4.0)):
            self.send(wall_cloud(x))
            self.wait(lambda d, i=i: d["clouds_integrated"] >= i + 1, "scan %d integrated" % i)
        mapped = self.wait(lambda d: d["blocks"] > 0, "blocks")["blocks"]
        # Two autosave periods after the last scan: the autosave holds it.
        time.sleep(2.5)
        self.wait(lambda d: d["autosaves"] >= 1 and d["blocks"] == mapped, "an autosave")
        self.assertTrue(os.path.isfile(path), path)
        rospy.loginfo("mapped %d blocks, autosaved to %s; killing %s", mapped, path, NODE)

        # A crash: SIGKILL, no chance to save anything more.
        api = rosgraph.Master("/test_tsdf_restart").lookupNode(NODE)
        pid = xmlrpc.client.ServerProxy(api).getPid("/test_tsdf_restart")[2]
        os.kill(pid, signal.SIGKILL)
        # The respawned node: a fresh process (clouds_received 0) with the map restored.
        d = self.wait(lambda d: d["clouds_received"] == 0, "the respawned node", timeout=60.0)
        self.assertEqual(d["restored_blocks"], mapped)
        self.assertEqual(d["blocks"], mapped)
        full = rospy.wait_for_message("/tr/tsdf_blocks", VoxelBlockArray, timeout=20.0)
        self.assertTrue(full.full_map)
        self.assertEqual(len(full.blocks), mapped)
        time.sleep(0.5)
        self.send(wall_cloud(5.0))
        d = self.wait(lambda d: d["clouds_integrated"] == 1, "a scan after the restart")
        self.assertGreaterEqual(d["blocks"], mapped)


if __name__ == "__main__":
    rospy.init_node("test_tsdf_restart")
    rostest.rosrun("marsupial_explorer", "tsdf_restart", TsdfRestart)
