#!/usr/bin/python3
"""Prints one summary line for the whole suite from the result files.

Counts every test case in the JUnit files under build/omni_robot/test_results
(gtest, rostest) plus the ctest entries that have no JUnit file of their own
(e.g. the install-tree consumer build). Exit code 1 if anything failed or no
test ran. Usage: test_summary.py BUILD_DIR
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET


def junit_counts(path):
    root = ET.parse(path).getroot()
    suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
    total = failed = skipped = 0
    failed_names = []
    for suite in suites:
        for case in suite.iter("testcase"):
            total += 1
            name = f"{case.get('classname', '')}.{case.get('name', '')}"
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                failed_names.append(name)
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                skipped += 1
    return total, failed, skipped, failed_names


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build/omni_robot"
    total = failed = skipped = 0
    failures = []
    parsed = set()
    for path in sorted(glob.glob(os.path.join(build, "test_results", "**", "*.xml"), recursive=True)):
        try:
            t, f, s, names = junit_counts(path)
        except ET.ParseError as exc:
            t, f, s, names = 1, 1, 0, [f"{os.path.basename(path)} (unreadable: {exc})"]
        total, failed, skipped = total + t, failed + f, skipped + s
        failures += names
        parsed.add(os.path.splitext(os.path.basename(path))[0])
    # ctest entries without their own JUnit file (catkin wrappers are named _ctest_*).
    for path in sorted(glob.glob(os.path.join(build, "Testing", "*", "Test.xml"))):
        root = ET.parse(path).getroot()
        for test in root.iter("Test"):
            if test.get("Status") is None:
                continue
            name = test.findtext("Name", "")
            status = test.get("Status")
            if name.startswith("_ctest_"):
                # catkin wrapper "_ctest_<pkg>_<kind>_<target>" owns "<kind>-<target>.xml";
                # count it only if that file is missing (the test crashed before writing it).
                rest = name[len("_ctest_omni_robot_"):] if name.startswith("_ctest_omni_robot_") else name
                kind, _, target = rest.partition("_")
                own = f"{kind}-{target}"
                if status != "passed" and own not in parsed:
                    failed += 1
                    total += 1
                    failures.append(name)
                continue
            total += 1
            if status != "passed":
                failed += 1
                failures.append(name)
    for name in failures:
        print(f"FAILED: {name}")
    passed = total - failed - skipped
    print(f"tests: {passed} passed, {failed} failed, {skipped} skipped")
    return 0 if failed == 0 and total > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
