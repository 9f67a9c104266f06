#!/usr/bin/env python3
"""Checks the evaluator's report of a short closed-loop mission (short_mission.test on
stairs_short, drop_mission.test on drop_cavern): the deployment zone within 2 m of the true
barrier, one accepted handoff of a graph far smaller than the map, the Husky never stuck and
never driven over a drop (0 falls), and the drone exploring the region beyond the barrier
(~min_region_fraction of it; ~combined_gain: both robots together more than the Husky alone).
With ~expect_deployment false (gen_open_mission.test, a world without a barrier): no zone, and
the Husky never stuck and never driven over a drop."""
import json
import os
import time
import unittest

import rospy
import rostest


class ShortMission(unittest.TestCase):
    def load_metrics(self):
        report = rospy.get_param("~report_dir")
        path = os.path.join(report, "metrics.json")
        deadline = time.time() + rospy.get_param("~timeout_s", 840.0)
        while time.time() < deadline and not rospy.is_shutdown():
            # report.md is written after metrics.json: both there means the report is complete.
            if os.path.exists(path) and os.path.exists(os.path.join(report, "report.md")):
                with open(path) as f:
                    return json.load(f)
            time.sleep(1.0)
        self.fail("no report in %s within the time limit" % report)

    def test_deploys_at_the_stairs_and_the_drone_explores_beyond(self):
        m = self.load_metrics()
        d, h, c = m["deployment"], m["handoff"], m["coverage"]
        summary = json.dumps({"deployment": d, "handoff": h, "coverage": c, "ground": m["ground"],
                              "realtime_factor": m["realtime_factor"]}, indent=1)
        rospy.loginfo("short mission metrics: %s", summary)
        self.assertFalse(m["ground"]["stuck"], summary)
        self.assertEqual(m["ground"]["falls"], 0, summary)
        if not rospy.get_param("~expect_deployment", True):
            self.assertFalse(d["declared"], summary)
            return
        self.assertTrue(d["declared"], summary)
        self.assertLessEqual(d["distance_to_barrier_m"], 2.0, summary)
        self.assertTrue(h["accepted"], summary)
        self.assertLessEqual(h["payload_to_map_ratio"], 0.02, summary)
        # stairs_short: the drone flies for about two minutes, most of the stairwell and gallery.
        self.assertGreaterEqual(c["deployment_region_fraction"],
                                rospy.get_param("~min_region_fraction", 0.5), summary)
        if rospy.get_param("~combined_gain", True):
            self.assertGreater(c["combined_m3"], c["ground_m3"], summary)


if __name__ == "__main__":
    rospy.init_node("test_short_mission")
    rostest.rosrun("marsupial_explorer", "short_mission", ShortMission)
