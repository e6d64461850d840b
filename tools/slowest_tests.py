#!/usr/bin/env python3
"""Prints the N slowest tests of a ctest run from its JUnit file (ctest --output-junit).

  python3 tools/slowest_tests.py BUILD/Testing/ctest.xml [-n 10]

`make test` calls it after ctest, pass or fail; a missing or unreadable file is said plainly
and exits 1.
"""
import argparse
import sys
import xml.etree.ElementTree as ET


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("junit", help="ctest's --output-junit file")
    ap.add_argument("-n", type=int, default=10, help="how many (default 10)")
    a = ap.parse_args()
    try:
        root = ET.parse(a.junit).getroot()
    except (OSError, ET.ParseError) as e:
        print(f"slowest_tests: cannot read {a.junit}: {e}", file=sys.stderr)
        return 1
    cases = []
    for tc in root.iter("testcase"):
        try:
            seconds = float(tc.get("time", "0"))
        except ValueError:
            seconds = 0.0
        status = tc.get("status", "")
        if tc.find("failure") is not None:
            status = "failed"
        elif tc.find("skipped") is not None:
            status = "skipped"
        cases.append((seconds, tc.get("name", "?"), "passed" if status in ("", "run") else status))
    cases.sort(reverse=True)
    total = sum(c[0] for c in cases)
    print(f"The {min(a.n, len(cases))} slowest of {len(cases)} tests ({total:.0f} s of test time in all):")
    for seconds, name, status in cases[:a.n]:
        print(f"  {seconds:8.1f} s  {name}  ({status})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
