#!/usr/bin/env python3
"""Fails when clang's -Wcomma finds a comma operator in the project's own C++.

Runs `clang++ -fsyntax-only -Wcomma` (every other warning off) over each translation unit of
the build's compile_commands.json that is a project source file: files under the source tree,
not in the build tree and not in a directory of generated code (a path component ending in
`_gen`). A warning counts wherever it points - the .cpp or a project header it includes -
unless that file is listed in the exclusion file (one path per line relative to the source
tree, a path ending in `/` names a directory, `#` starts a comment). Generated and third-party
headers come in through -isystem, where clang reports nothing.

Prints one `file:line:column: comma operator` line per finding (each once, however many
translation units include the header) and exits 1; exits 2 when a translation unit does not
compile with clang (it would otherwise go unchecked) or the compile database is missing.

A full run parses every translation unit (about 3 CPU-minutes, the Fast DDS and GoogleTest
headers dominate). The result of a unit is kept in the build tree (comma_check_cache.json)
with the files it included (clang's -MD list) and their modification times and sizes; a
later run parses again only the units whose command, clang or any included file changed,
the same rule make uses to rebuild an object. --no-cache parses everything.
"""

import argparse
import concurrent.futures
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile

WARNING = re.compile(r"^(?P<file>[^:\s][^:]*):(?P<line>\d+):(?P<col>\d+): warning: .*\[-Wcomma\]$")
CPP_SUFFIXES = (".cpp", ".cc", ".cxx")


def read_exclusions(path):
    entries = []
    if not path:
        return entries
    with open(path, encoding="utf-8") as f:
        for raw in f:
            entry = raw.split("#", 1)[0].strip()
            if entry:
                entries.append(entry)
    return entries


def is_excluded(rel_path, exclusions):
    for entry in exclusions:
        if entry.endswith("/"):
            if rel_path.startswith(entry):
                return True
        elif rel_path == entry:
            return True
    return False


def is_project_source(path, source_dir, build_dir):
    if not path.endswith(CPP_SUFFIXES):
        return False
    if os.path.commonpath([path, source_dir]) != source_dir:
        return False
    if os.path.commonpath([path, build_dir]) == build_dir:
        return False
    rel = os.path.relpath(path, source_dir)
    directories = rel.split(os.sep)[:-1]
    return not any(d.endswith("_gen") for d in directories)


def clang_command(entry, clang):
    """The build's own command with clang++, syntax only, and only -Wcomma."""
    if "arguments" in entry:
        args = list(entry["arguments"])
    else:
        args = shlex.split(entry["command"])
    result = [clang, "-fsyntax-only", "-Wno-everything", "-Wcomma"]
    skip_next = False
    rest = args[1:]
    for i, arg in enumerate(rest):
        if skip_next:
            skip_next = False
            continue
        if arg == "-o":
            skip_next = True
            continue
        # CMake's precompiled header (cmake/UuvPch.cmake) is GCC's: clang parses the
        # translation unit's own includes instead.
        if arg == "-include" and i + 1 < len(rest) and rest[i + 1].endswith("cmake_pch.hxx"):
            skip_next = True
            continue
        if arg == "-c" or (arg.startswith("-W") and not arg.startswith("-Wl,")):
            continue
        result.append(arg)
    return result


def read_depfile(path):
    """The prerequisites of a make rule written by clang -MD (spaces escaped as `\\ `)."""
    with open(path, encoding="utf-8") as f:
        text = f.read().replace("\\\n", " ")
    _, _, prerequisites = text.partition(": ")
    names = re.split(r"(?<!\\)\s+", prerequisites.strip())
    return [n.replace("\\ ", " ") for n in names if n]


def stamp(path):
    st = os.stat(path)
    return [st.st_mtime_ns, st.st_size]


def unchanged(cached, command):
    if cached is None or cached["command"] != command:
        return False
    try:
        return all(stamp(path) == mark for path, mark in cached["deps"])
    except OSError:
        return False


def check(entry, clang, cached):
    """(entry, returncode, clang's warnings and errors, cache record or None)."""
    command = clang_command(entry, clang)
    if unchanged(cached, command):
        return entry, 0, cached["stderr"], cached
    with tempfile.TemporaryDirectory() as tmp:
        depfile = os.path.join(tmp, "deps.d")
        proc = subprocess.run(command + ["-MD", "-MF", depfile], cwd=entry["directory"],
                              capture_output=True, text=True)
        if proc.returncode != 0:
            return entry, proc.returncode, proc.stderr, None
        try:
            deps = [os.path.join(entry["directory"], d) for d in read_depfile(depfile)]
            record = {"command": command, "stderr": proc.stderr,
                      "deps": [[d, stamp(d)] for d in deps]}
        except OSError:
            record = None
    return entry, proc.returncode, proc.stderr, record


def clang_version(clang):
    try:
        return subprocess.run([clang, "--version"], capture_output=True, text=True,
                              check=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"cannot run {clang}: {e} (apt-get install clang)")
        return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build-dir", required=True, help="holds compile_commands.json")
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--exclude", help="file of paths not to report (one per line)")
    parser.add_argument("--clang", default="clang++")
    parser.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--no-cache", action="store_true", help="parse every unit")
    options = parser.parse_args()

    source_dir = os.path.realpath(options.source_dir)
    build_dir = os.path.realpath(options.build_dir)
    database_path = os.path.join(build_dir, "compile_commands.json")
    if not os.path.isfile(database_path):
        print(f"{database_path}: missing (configure with CMAKE_EXPORT_COMPILE_COMMANDS ON)")
        return 2
    with open(database_path, encoding="utf-8") as f:
        database = json.load(f)
    exclusions = read_exclusions(options.exclude)
    version = clang_version(options.clang)
    if version is None:
        return 2

    cache_path = os.path.join(build_dir, "comma_check_cache.json")
    cache = {}
    if not options.no_cache and os.path.isfile(cache_path):
        try:
            with open(cache_path, encoding="utf-8") as f:
                stored = json.load(f)
            if stored.get("clang") == version:
                cache = stored["units"]
        except (OSError, ValueError, KeyError):
            cache = {}

    # One compile of each file: a source built into several targets has the same code.
    units = {}
    for entry in database:
        path = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
        if is_project_source(path, source_dir, build_dir) and path not in units:
            units[path] = dict(entry, file=path)
    if not units:
        print(f"{database_path}: no project translation unit found")
        return 2

    findings = set()
    broken = []
    new_cache = {}
    reused = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=options.jobs) as pool:
        results = pool.map(lambda e: check(e, options.clang, cache.get(e["file"])), units.values())
        for entry, returncode, stderr, record in results:
            path = entry["file"]
            if record is not None:
                new_cache[path] = record
                reused += record is cache.get(path)
            if returncode != 0:
                broken.append((path, stderr))
            for line in stderr.splitlines():
                match = WARNING.match(line)
                if not match:
                    continue
                where = os.path.realpath(os.path.join(entry["directory"], match["file"]))
                rel = os.path.relpath(where, source_dir)
                if rel.startswith("..") or is_excluded(rel, exclusions):
                    continue
                findings.add((rel, int(match["line"]), int(match["col"])))

    try:
        with open(cache_path + ".tmp", "w", encoding="utf-8") as f:
            json.dump({"clang": version, "units": new_cache}, f)
        os.replace(cache_path + ".tmp", cache_path)
    except OSError as e:
        print(f"note: {cache_path} not written ({e}): the next run parses everything again")

    for rel, line, col in sorted(findings):
        print(f"{rel}:{line}:{col}: comma operator (one statement per line)")
    for path, stderr in broken:
        print(f"{os.path.relpath(path, source_dir)}: clang++ could not compile it:\n{stderr}")
    print(f"checked {len(units)} translation units ({len(units) - reused} parsed, {reused} "
          f"unchanged since the last run): {len(findings)} comma operator(s)")
    if broken:
        return 2
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
