#!/usr/bin/python3
"""Checks the tree's layering: one library per folder of src/dexmpc (CMakeLists.txt's
dexmpc_area calls), each including only the areas it links, directly or through them, and no
two areas reaching each other.

    tools/check_layers.py [REPO]     # prints each violation; exit status 1 if there is one

An include of another area that the area does not link is a dependency CMake does not know of
(it builds today only because something else links it); a cycle means two folders are one
library in two places.
"""
import os
import re
import sys

AREA_CALL = re.compile(r"^\s*dexmpc_area\((\w+)([^)]*)\)", re.MULTILINE)
INCLUDE = re.compile(r'^\s*#\s*include\s+"dexmpc/(\w+)/', re.MULTILINE)


def linked_areas(cmake_text):
    """{area: the areas its dexmpc_area call links} from CMakeLists.txt."""
    links = {}
    for name, arguments in AREA_CALL.findall(cmake_text):
        links[name] = {a[len("dexmpc_"):] for a in arguments.split() if a.startswith("dexmpc_")}
    return links


def included_areas(src_root, area):
    """{other area: the first file of `area` that includes it}."""
    found = {}
    folder = os.path.join(src_root, area)
    for directory, _, files in sorted(os.walk(folder)):
        for name in sorted(files):
            if not name.endswith((".h", ".cc")):
                continue
            path = os.path.join(directory, name)
            with open(path, encoding="utf-8") as f:
                for other in INCLUDE.findall(f.read()):
                    if other != area:
                        found.setdefault(other, os.path.relpath(path, os.path.dirname(os.path.dirname(src_root))))
    return found


def reachable(graph, start):
    seen, stack = set(), [start]
    while stack:
        for nxt in graph.get(stack.pop(), ()):
            if nxt not in seen:
                seen.add(nxt)
                stack.append(nxt)
    return seen


def violations(repo):
    """The layering's violations in the tree at `repo`, as sentences."""
    with open(os.path.join(repo, "CMakeLists.txt"), encoding="utf-8") as f:
        links = linked_areas(f.read())
    src_root = os.path.join(repo, "src", "dexmpc")
    folders = sorted(d for d in os.listdir(src_root) if os.path.isdir(os.path.join(src_root, d)))
    problems = []
    includes = {}
    for area in folders:
        if area not in links:
            problems.append(f"src/dexmpc/{area}: a folder without its dexmpc_area() in CMakeLists.txt")
            continue
        includes[area] = included_areas(src_root, area)
        allowed = reachable(links, area)
        for other, path in sorted(includes[area].items()):
            if other not in allowed:
                problems.append(f"{path}: includes dexmpc/{other}/, which dexmpc_{area} does not link")
    for area in sorted(includes):
        for other in sorted(includes[area]):
            if other < area and area in includes.get(other, {}):
                problems.append(f"dexmpc/{area} and dexmpc/{other} include each other "
                                f"({includes[area][other]}, {includes[other][area]})")
    for area in sorted(links):
        if area in reachable(links, area):
            problems.append(f"CMakeLists.txt: dexmpc_{area} links itself through its dependencies")
    return problems


def main(argv):
    repo = argv[1] if len(argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    problems = violations(repo)
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
