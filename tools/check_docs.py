#!/usr/bin/python3
"""Checks that the documentation stays a front door a newcomer can follow:

- README.md has at most 250 lines (the rest belongs in docs/);
- no file under the tree's own folders names a numbered stage of development ("session" or
  "issue" followed by a number), in its text or its path: a reader cannot look such a number
  up. docs/history.md, the one history file, is the exception;
- every relative link and image of README.md and docs/*.md names a file that exists.

    tools/check_docs.py [REPO]     # prints each violation; exit status 1 if there is one
"""
import os
import re
import sys

README_MAX_LINES = 250
FOLDERS = ("docs", "src", "tests", "apps", "python", "tools", "examples", "scripts", "sweeps", "models")
HISTORY = "docs/history.md"
STAGE = re.compile(r"\bsession [0-9]+|\bissue [0-9]+|session[0-9]+", re.IGNORECASE)
# [text](target) and ![alt](target); the target ends at whitespace or the closing parenthesis.
LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
EXTERNAL = re.compile(r"^[a-z][a-z0-9+.-]*:", re.IGNORECASE)  # http:, https:, mailto:, ...


def tree_files(root):
    """The relative paths of README.md and of every file under FOLDERS (no hidden or cache folders)."""
    paths = ["README.md"] if os.path.isfile(os.path.join(root, "README.md")) else []
    for folder in FOLDERS:
        for directory, subdirectories, files in os.walk(os.path.join(root, folder)):
            subdirectories[:] = sorted(d for d in subdirectories if not d.startswith(".") and d != "__pycache__")
            for name in sorted(files):
                paths.append(os.path.relpath(os.path.join(directory, name), root).replace(os.sep, "/"))
    return paths


def read_text(path):
    with open(path, "rb") as f:
        return f.read().decode("utf-8", errors="replace")


def stage_violations(root):
    problems = []
    for path in tree_files(root):
        if path == HISTORY:
            continue
        match = STAGE.search(path)
        if match:
            problems.append(f"{path}: its name dates it by a stage of development (\"{match.group(0)}\")")
        for number, line in enumerate(read_text(os.path.join(root, path)).splitlines(), 1):
            match = STAGE.search(line)
            if match:
                problems.append(f"{path}:{number}: names a stage of development (\"{match.group(0)}\"): "
                                f"write what is, or move it to {HISTORY}")
    return problems


def link_violations(root):
    pages = ["README.md"]
    docs = os.path.join(root, "docs")
    if os.path.isdir(docs):
        pages += sorted("docs/" + name for name in os.listdir(docs) if name.endswith(".md"))
    problems = []
    for page in pages:
        full = os.path.join(root, page)
        if not os.path.isfile(full):
            continue
        for number, line in enumerate(read_text(full).splitlines(), 1):
            for target in LINK.findall(line):
                if EXTERNAL.match(target) or target.startswith("#"):
                    continue
                file_part = target.split("#", 1)[0]
                resolved = os.path.normpath(os.path.join(os.path.dirname(full), file_part))
                if not os.path.exists(resolved):
                    problems.append(f"{page}:{number}: the link \"{target}\" names no file")
    return problems


def readme_violations(root):
    path = os.path.join(root, "README.md")
    if not os.path.isfile(path):
        return ["README.md: missing"]
    lines = len(read_text(path).splitlines())
    if lines > README_MAX_LINES:
        return [f"README.md: {lines} lines, more than {README_MAX_LINES}: move the detail to docs/"]
    return []


def violations(root):
    return readme_violations(root) + stage_violations(root) + link_violations(root)


def main(argv):
    root = argv[1] if len(argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    problems = violations(root)
    for problem in problems:
        print(problem)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
