#!/usr/bin/python3
"""Checks the layered house (docs/ARCHITECTURE.md): every library folder includes only libraries on
lower floors (no upward include, hence no loop) and no other folder's private src/ headers, each
library has its public headers under <folder>/include/edgebench/<folder>/, and, given a Ninja
build folder, that the tokenizer links core alone: the link line of the tokenizer-only tests holds
no assimp, meshoptimizer or Eigen, and no tokenizer source is compiled with their include paths.

Usage: scripts/check-layers.py [--build BUILD_DIR]     exit 0 when the house holds, 1 otherwise.
"""
import argparse
import json
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Floor of each library folder; a folder may include its own headers and those of lower floors.
FLOORS = {
    "core": 1,
    "load": 2, "tokenizer": 2,
    "batch": 3,
    "metrics": 4, "prep": 4, "render": 4,
    "eval": 5, "reports": 5,
    "cli": 6, "python": 6,
}
PROGRAMS = {"cli", "python"}  # no public headers: they call the libraries
# What the tokenizer must not pull in (issue 29): the loaders' dependencies.
FOREIGN_TO_TOKENIZER = ("assimp", "meshoptimizer", "eigen")
TOKENIZER_ONLY_TESTS = ("test_tokenizer", "test_grammar", "test_properties", "test_golden", "test_orient")

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def source_files(folder):
    for base, _, names in os.walk(os.path.join(ROOT, folder)):
        for name in sorted(names):
            if name.endswith((".h", ".hpp", ".cpp", ".cc")):
                yield os.path.join(base, name)


def check_includes():
    problems = []
    for folder, floor in FLOORS.items():
        if folder not in PROGRAMS and not os.path.isdir(os.path.join(ROOT, folder, "include", "edgebench", folder)):
            problems.append(f"{folder}/: no public header folder include/edgebench/{folder}/")
        for path in source_files(folder):
            text = open(path, encoding="utf-8").read()
            rel = os.path.relpath(path, ROOT)
            for target in INCLUDE.findall(text):
                m = re.match(r"edgebench/([a-z_]+)/", target)
                if m:
                    other = m.group(1)
                    if other not in FLOORS:
                        problems.append(f"{rel}: includes {target}: {other}/ is not a library of the house")
                    elif other != folder and FLOORS[other] >= floor:
                        problems.append(f"{rel}: includes {target}: {other}/ (floor {FLOORS[other]}) is not below "
                                        f"{folder}/ (floor {floor})")
                elif ".." in target.split("/"):
                    problems.append(f"{rel}: includes {target}: another folder's private header")
    return problems


def ninja_link_libraries(build_ninja, target):
    """The LINK_LIBRARIES variable of the build statement that makes bin/<target>."""
    lines = open(build_ninja, encoding="utf-8").read().split("\n")
    for i, line in enumerate(lines):
        if re.match(rf"build bin/{re.escape(target)}[ :]", line):
            for follow in lines[i + 1:]:
                if not follow.startswith("  "):
                    break
                if follow.strip().startswith("LINK_LIBRARIES = "):
                    return follow.strip()[len("LINK_LIBRARIES = "):]
            return ""
    return None


def check_tokenizer_links(build):
    problems = []
    build_ninja = os.path.join(build, "build.ninja")
    if not os.path.exists(build_ninja):
        print(f"check-layers: {build_ninja} missing (not a Ninja build): link lines not checked")
        return problems
    for test in TOKENIZER_ONLY_TESTS:
        libs = ninja_link_libraries(build_ninja, test)
        if libs is None:
            problems.append(f"{test}: no link statement in {build_ninja}")
            continue
        for foreign in FOREIGN_TO_TOKENIZER:
            if foreign in libs.lower():
                problems.append(f"{test} (tokenizer + core) links {foreign}")
    commands = json.load(open(os.path.join(build, "compile_commands.json"), encoding="utf-8"))
    tokenizer_sources = [c for c in commands if os.path.relpath(c["file"], ROOT).startswith(("tokenizer/", "core/"))]
    if not tokenizer_sources:
        problems.append("compile_commands.json lists no tokenizer or core source")
    for c in tokenizer_sources:
        flags = c.get("command", " ".join(c.get("arguments", []))).lower()
        for foreign in FOREIGN_TO_TOKENIZER:
            if re.search(rf"-(i|isystem)\s*\S*{foreign}", flags):
                problems.append(f"{os.path.relpath(c['file'], ROOT)} is compiled with {foreign}'s include path")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", help="a Ninja build folder (build/): also check the tokenizer's link line")
    args = parser.parse_args()
    problems = check_includes()
    if args.build:
        problems += check_tokenizer_links(args.build)
    for p in problems:
        print("check-layers:", p)
    if not problems:
        print(f"check-layers: {len(FLOORS)} folders on {max(FLOORS.values())} floors, no upward include"
              + ("; the tokenizer links core alone" if args.build else ""))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
