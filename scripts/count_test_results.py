#!/usr/bin/env python3
"""Counts gtest/rostest cases in catkin's JUnit result files; prints failures and 'N passed, N failed'."""
import glob
import os
import sys
import xml.etree.ElementTree as ET


def main(result_dir):
    passed = failed = skipped = 0
    problems = []
    files = sorted(glob.glob(os.path.join(result_dir, "**", "*.xml"), recursive=True))
    for path in files:
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as err:
            failed += 1
            problems.append(f"{os.path.basename(path)}: unreadable result file ({err})")
            continue
        # rostest-*.xml wraps each test node in one case whose cases rosunit-*.xml already holds:
        # count its failures (a test node that crashed leaves no rosunit file) but not its passes.
        wrapper = os.path.basename(path).startswith("rostest-")
        for case in root.iter("testcase"):
            name = f"{case.get('classname', '')}.{case.get('name', '')}"
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                node = case.find("failure")
                if node is None:
                    node = case.find("error")
                text = (node.get("message") or node.text or "").strip().splitlines()
                problems.append(f"{os.path.basename(path)}: {name}: {text[0] if text else ''}")
            elif wrapper:
                continue
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                skipped += 1
            else:
                passed += 1
    for p in problems:
        print("FAILED " + p)
    print(f"result files: {len(files)}, skipped: {skipped}")
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
