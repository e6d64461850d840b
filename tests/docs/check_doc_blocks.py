#!/usr/bin/env python3
"""Runs the shell blocks of the docs that are marked runnable, as a user would type them.

A fenced block is runnable when the line right before its opening fence is exactly
`<!-- runnable -->` and the fence is ```sh (or ```bash). Each runnable block of README.md and
docs/*.md runs with `bash -e -o pipefail` in a fresh temporary directory, with the build's
bin directory first on PATH and the repository root in $UUV_REPO. A block that exits non-zero
(or runs longer than --timeout) fails the test, which names FILE:LINE of the block and prints
its output.

It also checks that every relative link of those files names an existing file and, for a
link to a heading of a markdown file, an existing heading (the files `make results`
generates, docs/results.md and docs/figures/, are exempt), and that every marker is followed
by a shell fence.

Exit codes: 0 every block passed, 1 a block or a link failed, 2 bad arguments.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

MARKER = "<!-- runnable -->"
FENCE_OPEN = re.compile(r"^```(sh|bash)\s*$")
FENCE_CLOSE = re.compile(r"^```\s*$")
LINK = re.compile(r"\]\(([^)\s]+)\)")
GENERATED = ("docs/results.md", "docs/figures/")


class Block:
    def __init__(self, path, line, text):
        self.path = path
        self.line = line
        self.text = text


def doc_files(repo):
    files = [repo / "README.md"]
    files += sorted((repo / "docs").glob("*.md"))
    return [f for f in files if f.is_file()]


def fence_of(text):
    """The backtick run that opens or closes a fence on this line, or None."""
    match = re.match(r"^(`{3,})", text)
    return match.group(1) if match else None


def scan(lines):
    """Yields (index, text, fence_state) per line: fence_state is None outside fences,
    else the open fence's backtick run (the fence lines themselves included)."""
    open_fence = None
    for index, text in enumerate(lines):
        run = fence_of(text)
        if open_fence is None:
            if run:
                open_fence = run
            yield index, text, open_fence
        else:
            yield index, text, open_fence
            if run and len(run) >= len(open_fence) and text.strip() == run:
                open_fence = None


def extract_blocks(path, rel):
    """Returns (blocks, errors) of one markdown file. A marker inside another fenced block
    (an example of the convention) does not count."""
    lines = path.read_text(encoding="utf-8").splitlines()
    blocks = []
    errors = []
    outside = [state is None for _, _, state in scan(lines)]
    for i, text in enumerate(lines):
        if text.strip() != MARKER or not outside[i]:
            continue
        marker_line = i + 1
        if i + 1 >= len(lines) or not FENCE_OPEN.match(lines[i + 1]):
            errors.append(f"{rel}:{marker_line}: {MARKER} is not followed by a ```sh fence")
            continue
        start = i + 2
        end = start
        while end < len(lines) and not FENCE_CLOSE.match(lines[end]):
            end += 1
        if end >= len(lines):
            errors.append(f"{rel}:{marker_line + 1}: the runnable block has no closing fence")
            continue
        blocks.append(Block(rel, marker_line + 1, "\n".join(lines[start:end]) + "\n"))
    return blocks, errors


def outside_code(lines):
    """Yields (line number, text) of the lines outside fenced code blocks."""
    for index, text, state in scan(lines):
        if state is None:
            yield index + 1, text


def anchors(path):
    """The anchors GitHub gives the headings of a markdown file."""
    found = set()
    counts = {}
    for _, text in outside_code(path.read_text(encoding="utf-8").splitlines()):
        match = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", text)
        if not match:
            continue
        slug = re.sub(r"[^\w\- ]", "", match.group(1).lower()).replace(" ", "-")
        n = counts.get(slug, 0)
        counts[slug] = n + 1
        found.add(slug if n == 0 else f"{slug}-{n}")
    return found


def check_links(path, rel, repo):
    errors = []
    lines = path.read_text(encoding="utf-8").splitlines()
    for number, text in outside_code(lines):
        for target in LINK.findall(text):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):
                continue
            file_part, _, anchor = target.partition("#")
            resolved = (path.parent / file_part).resolve() if file_part else path.resolve()
            try:
                in_repo = resolved.relative_to(repo.resolve()).as_posix()
            except ValueError:
                errors.append(f"{rel}:{number}: link '{target}' leaves the repository")
                continue
            if in_repo.startswith(GENERATED):
                continue
            if not resolved.exists():
                errors.append(f"{rel}:{number}: link '{target}' names no file ({in_repo})")
                continue
            if anchor and resolved.suffix == ".md" and anchor not in anchors(resolved):
                errors.append(f"{rel}:{number}: link '{target}': {in_repo} has no heading #{anchor}")
    return errors


def run_block(block, bin_dir, repo, timeout_s):
    """Returns (ok, seconds, output)."""
    env = dict(os.environ)
    env["PATH"] = str(bin_dir) + os.pathsep + env.get("PATH", "")
    env["UUV_REPO"] = str(repo)
    with tempfile.TemporaryDirectory(prefix="uuv_doc_block_") as work:
        started = time.monotonic()
        try:
            proc = subprocess.run(
                ["bash", "-e", "-o", "pipefail", "-c", block.text],
                cwd=work,
                env=env,
                stdin=subprocess.DEVNULL,
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
                timeout=timeout_s,
                start_new_session=True,
            )
        except subprocess.TimeoutExpired as timeout:
            output = timeout.output.decode(errors="replace") if timeout.output else ""
            return False, time.monotonic() - started, output + f"\n(timed out after {timeout_s} s)"
        seconds = time.monotonic() - started
        output = proc.stdout.decode(errors="replace")
        if proc.returncode != 0:
            return False, seconds, output + f"\n(exit code {proc.returncode})"
        return True, seconds, output


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", required=True, help="the build's bin directory")
    parser.add_argument("--repo", required=True, help="the repository root")
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds per block")
    parser.add_argument("--list", action="store_true", help="list the runnable blocks, run nothing")
    args = parser.parse_args(argv)

    bin_dir = Path(args.bin).resolve()
    repo = Path(args.repo).resolve()
    if not bin_dir.is_dir():
        print(f"--bin: {bin_dir} is not a directory", file=sys.stderr)
        return 2
    if not (repo / "README.md").is_file():
        print(f"--repo: {repo} has no README.md", file=sys.stderr)
        return 2

    blocks = []
    errors = []
    for path in doc_files(repo):
        rel = path.relative_to(repo).as_posix()
        file_blocks, file_errors = extract_blocks(path, rel)
        blocks += file_blocks
        errors += file_errors
        errors += check_links(path, rel, repo)

    if args.list:
        for block in blocks:
            print(f"{block.path}:{block.line}")
            print(block.text, end="")
        return 0

    failed = 0
    for block in blocks:
        ok, seconds, output = run_block(block, bin_dir, repo, args.timeout)
        if ok:
            print(f"ok    {block.path}:{block.line} ({seconds:.1f} s)")
            continue
        failed += 1
        print(f"FAIL  {block.path}:{block.line} ({seconds:.1f} s)")
        print("  block:")
        for line in block.text.splitlines():
            print(f"    {line}")
        print("  output:")
        for line in output.splitlines():
            print(f"    {line}")
    for error in errors:
        print(f"FAIL  {error}")

    print(f"{len(blocks)} runnable block(s), {failed} failed; {len(errors)} other problem(s)")
    if not blocks:
        print("FAIL  no runnable block found: the marker is '" + MARKER + "'")
        return 1
    return 1 if failed or errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
