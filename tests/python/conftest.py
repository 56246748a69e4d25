"""What the Python module's tests share: the source tree, the lift task, the built dexmpc program.

ctest runs each test_*.py with PYTHONPATH at the built module and DEXMPC_BINARY at the program;
by hand:

    PYTHONPATH=build/release/python DEXMPC_BINARY=build/release/dexmpc \\
        /usr/bin/python3 -m pytest -p no:cacheprovider tests/python
"""

import os

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LIFT_TASK = os.path.join(ROOT, "models", "phantom_lift", "task.xml")
ROTATE_TASK = os.path.join(ROOT, "models", "phantom_rotate", "task.xml")
FOLLOWER_TASK = os.path.join(ROOT, "tests", "common", "follower_task.xml")  # a slider following a target


@pytest.fixture
def dexmpc_binary():
    path = os.environ.get("DEXMPC_BINARY", os.path.join(ROOT, "build", "release", "dexmpc"))
    if not os.access(path, os.X_OK):
        pytest.fail(f"{path}: no dexmpc program (build dexmpc_cli, or set DEXMPC_BINARY)")
    return path
