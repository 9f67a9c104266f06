#!/usr/bin/env python3
"""Every node refuses a misspelled key (param_typos.test). For each node and each shipped config
it loads (config/*/*.yaml), the test loads that file into a fresh private namespace and starts the
node's binary there: with the file as shipped the node must come up and run (it neither exits nor
refuses its configuration); with one key misspelled (a letter added to a key inside a section where
the file has sections) it must exit with code 2 and name the misspelled key. A misspelled key used
to log a warning only, and the default it meant to override silently stayed in force."""
import os
import subprocess
import tempfile
import time
import unittest

import rosparam
import rospkg
import rospy
import rostest

PKG = "marsupial_explorer"
STARTUP_S = 4.0  # the shipped config: the node must still be running after this long
EXIT_TIMEOUT_S = 30.0


def cases(report_dir):
    """(binary, config file or None, extra private parameters) per node and shipped config."""
    world = "stairs_short"
    return [
        ("elevation_mapping_node", "config/ground/elevation.yaml", {}),
        ("semantic_fusion_node", "config/ground/semantics.yaml",
         {"label_map": os.path.join(package_dir(), "config/ground/label_map.yaml")}),
        ("trav_tsdf_node", "config/ground/tsdf.yaml", {}),
        ("trav_tsdf_node", "config/aerial/tsdf.yaml", {}),
        ("graph_planner_node", "config/ground/planner.yaml", {"handoff_enabled": False}),
        ("graph_planner_node", "config/aerial/planner.yaml", {}),
        ("graph_handoff_node", "config/aerial/handoff.yaml", {}),
        ("graph_visualizer_node", "config/graph_visualizer.yaml", {}),
        ("mission_sim_node", "config/mission/mission_sim.yaml", {"world": world}),
        ("mission_evaluator_node", None, {"world": world, "report_dir": report_dir}),
    ]


def package_dir():
    return rospkg.RosPack().get_path(PKG)


def binary(name):
    """The node's executable in the catkin devel space this test runs from."""
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        path = os.path.join(prefix, "lib", PKG, name)
        if os.access(path, os.X_OK):
            return path
    raise RuntimeError("no executable %s under CMAKE_PREFIX_PATH" % name)


def typo_of(params):
    """A misspelled key of the config: in the first section if it has one, else at the top."""
    for key in sorted(params):
        if isinstance(params[key], dict) and params[key]:
            sub = sorted(params[key])[0]
            return "%s/%sx" % (key, sub), params[key][sub]
    key = sorted(params)[0]
    return "%sx" % key, params[key]


class ParamTypos(unittest.TestCase):
    def setUp(self):
        self.report_dir = tempfile.mkdtemp(prefix="param_typos_")

    def start(self, name, config, extra, typo):
        """Loads the node's private parameters into /typo_test/<name> and starts the node there.
        Returns the process and the misspelled key's full name (None without a typo)."""
        ns = "/typo_test/%s" % name
        try:
            rospy.delete_param(ns)
        except KeyError:
            pass
        params = {}
        if config:
            for p, _ in rosparam.load_file(os.path.join(package_dir(), config)):
                params.update(p)
        params.update(extra)
        full = None
        if typo:
            key, value = typo_of(params)
            full = "%s/%s" % (ns, key)
            rosparam.upload_params(ns, params)
            rospy.set_param(full, value)
        else:
            rosparam.upload_params(ns, params)
        proc = subprocess.Popen([binary(name), "__name:=%s" % name, "__ns:=/typo_test"],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                universal_newlines=True)
        return proc, full

    def test_shipped_configs_run_and_a_misspelled_key_is_refused(self):
        for name, config, extra in cases(self.report_dir):
            label = "%s with %s" % (name, config or "its parameters")
            proc, _ = self.start(name, config, extra, typo=False)
            time.sleep(STARTUP_S)
            code = proc.poll()
            if code is None:
                proc.terminate()
            out = proc.communicate(timeout=EXIT_TIMEOUT_S)[0]
            self.assertIsNone(code, "%s exited with %s: %s" % (label, code, out[-2000:]))

            proc, full = self.start(name, config, extra, typo=True)
            try:
                out = proc.communicate(timeout=EXIT_TIMEOUT_S)[0]
            except subprocess.TimeoutExpired:
                proc.kill()
                out = proc.communicate()[0]
                self.fail("%s kept running with %s set: %s" % (label, full, out[-2000:]))
            self.assertEqual(proc.returncode, 2, "%s: %s" % (label, out[-2000:]))
            self.assertIn(full, out, label)


if __name__ == "__main__":
    rospy.init_node("param_typos_test", anonymous=True)
    rostest.rosrun(PKG, "param_typos", ParamTypos)
