#!/usr/bin/env python3
"""The platform's elements are found by name in one place: src/dexmpc/core/platform.cc.

Everything else takes them from a const Platform (core/platform.h). This check reads the C++ of
src/, apps/, python/ and bench/ and reports
  - a call of FindArms or CountArms (the arm search, internal to platform.cc);
  - a name lookup (mj_name2id, RequireId) of the platform's elements: "object", "target",
    "object_center", "object_marker...", "arm...";
  - a write to MuJoCo's collision table (mjCOLLISIONFUNC) outside core/sphere_cylinder_collision.cc:
    the sphere-cylinder collider is a property of each model, set where the model is made;
  - a namespace-scope variable initialized by a collider call (a static initializer that installs
    a collider before main), in tests/ too.
Usage: check_platform.py [REPO]; exit status 1 and one line per finding when there are any.
"""
import os
import re
import sys

SOURCE_DIRS = ("src", "apps", "python", "bench")
PLATFORM = os.path.join("src", "dexmpc", "core", "platform.cc")
COLLIDER = os.path.join("src", "dexmpc", "core", "sphere_cylinder_collision.cc")
EXTENSIONS = (".h", ".cc")

ARM_SEARCH = re.compile(r"\b(FindArms|CountArms)\s*\(")
NAME_LOOKUP = re.compile(r"\b(mj_name2id|RequireId)\s*\([^;]*\"(object|target|object_center|object_marker[^\"]*|arm[^\"]*)\"")
TABLE_WRITE = re.compile(r"\bmjCOLLISIONFUNC\b")
# a declaration at column 0 (namespace scope) whose initializer calls something named ...Collider
STATIC_COLLIDER = re.compile(r"^(inline\s+|static\s+|const\s+|constexpr\s+)*[\w:<>]+\s+\w+\s*=.*\w*Collider\w*\s*\(")


def sources(repo, dirs):
    for top in dirs:
        root = os.path.join(repo, top)
        for folder, _, files in os.walk(root):
            for name in sorted(files):
                if name.endswith(EXTENSIONS):
                    path = os.path.join(folder, name)
                    yield os.path.relpath(path, repo), path


def strip_comment(line):
    return line.split("//", 1)[0]


def violations(repo):
    found = []
    for rel, path in sources(repo, SOURCE_DIRS):
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
        for number, line in enumerate(lines, 1):
            code = strip_comment(line)
            where = f"{rel}:{number}"
            if rel != PLATFORM and ARM_SEARCH.search(code):
                found.append(f"{where}: the arms are the Platform's (core/platform.h), not searched again")
            if rel != PLATFORM and NAME_LOOKUP.search(code):
                found.append(f"{where}: a platform element looked up by name outside core/platform.cc")
            if rel != COLLIDER and TABLE_WRITE.search(code):
                found.append(f"{where}: MuJoCo's collision table is written only by core/sphere_cylinder_collision.cc")
    for rel, path in sources(repo, SOURCE_DIRS + ("tests",)):
        with open(path, encoding="utf-8") as f:
            for number, line in enumerate(f.read().splitlines(), 1):
                if STATIC_COLLIDER.search(strip_comment(line)):
                    found.append(f"{rel}:{number}: a static initializer sets a collider; set it where the model is made")
    return found


def main(argv):
    repo = argv[1] if len(argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    found = violations(repo)
    for line in found:
        print(line)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
