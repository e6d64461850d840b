#!/usr/bin/env python3
"""Fails when a project C++ file differs from what clang-format makes of it.

Runs `clang-format --dry-run --Werror` (the committed .clang-format, clang-format 14: other
versions format differently) over every tracked C++ file (`git ls-files '*.cpp' '*.hpp' '*.h'
'*.cc'`) except those in the exclusion file (one path per line relative to the source tree, a
path ending in `/` names a directory, `#` starts a comment). Prints the files that need
`clang-format -i` and exits 1; exits 2 when clang-format or git cannot be run.
"""

import argparse
import os
import re
import subprocess
import sys

from check_comma import is_excluded, read_exclusions

PATTERNS = ["*.cpp", "*.hpp", "*.h", "*.cc"]
FINDING = re.compile(r"^(?P<file>[^:\s][^:]*):\d+:\d+: (error|warning): code should be clang-formatted")
BATCH = 50  # files per clang-format call: a short command line, still few processes


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--exclude", help="file of paths not to check (one per line)")
    parser.add_argument("--clang-format", default="clang-format")
    options = parser.parse_args()
    source_dir = os.path.realpath(options.source_dir)

    try:
        version = subprocess.run([options.clang_format, "--version"], capture_output=True,
                                 text=True, check=True).stdout.strip()
        files = subprocess.run(["git", "ls-files", "--"] + PATTERNS, cwd=source_dir,
                               capture_output=True, text=True, check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"cannot run {e}: the check needs git and clang-format 14 (apt-get install "
              "clang-format)")
        return 2
    if not re.search(r"version 14\.", version):
        print(f"{options.clang_format}: {version}: the committed style is clang-format 14's")
        return 2

    exclusions = read_exclusions(options.exclude)
    checked = [f for f in files if not is_excluded(f, exclusions) and os.path.isfile(
        os.path.join(source_dir, f))]
    unformatted = set()
    for start in range(0, len(checked), BATCH):
        proc = subprocess.run([options.clang_format, "--dry-run", "--Werror", "--style=file"]
                              + checked[start:start + BATCH], cwd=source_dir,
                              capture_output=True, text=True)
        for line in proc.stderr.splitlines():
            match = FINDING.match(line)
            if match:
                unformatted.add(match["file"])
        if proc.returncode != 0 and not unformatted.intersection(checked[start:start + BATCH]):
            print(f"clang-format failed:\n{proc.stderr}")
            return 2

    for f in sorted(unformatted):
        print(f"{f}: not clang-formatted (clang-format -i {f})")
    print(f"checked {len(checked)} files ({len(files) - len(checked)} excluded): "
          f"{len(unformatted)} not formatted")
    return 1 if unformatted else 0


if __name__ == "__main__":
    sys.exit(main())
