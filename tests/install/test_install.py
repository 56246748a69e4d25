"""`cmake --install` of a build into a fresh prefix, and what is built on that prefix alone: the
installed program and Python module read the installed data, every library is a namespaced target
of the CMake package, and examples/consumer (out of the tree) builds against it and plans what the
build's own `dexmpc plan` plans.

Environment: DEXMPC_BUILD_DIR (the build to install), DEXMPC_PYTHON_MODULE (1 when it has one)."""
import csv
import os
import pathlib
import re
import subprocess
import tempfile
import unittest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ["DEXMPC_BUILD_DIR"])
LIFT = "models/phantom_lift/task.xml"


def run(*command, cwd=None, env=None):
    """The command's standard output; a failure names the command and shows its output."""
    done = subprocess.run([str(c) for c in command], cwd=cwd, env=env, capture_output=True, text=True, timeout=600)
    if done.returncode != 0:
        raise AssertionError(f"{' '.join(map(str, command))}: exit {done.returncode}\n{done.stdout}\n{done.stderr}")
    return done.stdout


class InstalledPrefix(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="dexmpc-install-")
        cls.prefix = pathlib.Path(cls.tmp.name) / "prefix"
        run("cmake", "--install", BUILD, "--prefix", cls.prefix)
        # a working folder outside the source tree: nothing is found relative to it
        cls.outside = pathlib.Path(cls.tmp.name) / "elsewhere"
        cls.outside.mkdir()
        cls.data = cls.prefix / "share" / "dexmpc"

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_the_installed_program_reads_the_installed_data(self):
        program = self.prefix / "bin" / "dexmpc"
        self.assertIn(f"data: {self.data}", run(program, "--version", cwd=self.outside))
        run(program, "experiment", "rotate-90", "--check-only", cwd=self.outside)

    def test_the_data_directory_can_be_moved(self):
        env = dict(os.environ, DEXMPC_DATA_DIR=str(self.outside))
        self.assertIn(f"data: {self.outside}", run(self.prefix / "bin" / "dexmpc", "--version", env=env))

    def test_the_installed_python_module_reads_the_installed_data(self):
        modules = self.prefix / "lib" / "python3" / "dist-packages"
        if os.environ.get("DEXMPC_PYTHON_MODULE") != "1":  # a build without the module installs none
            self.assertFalse(modules.exists())
            return
        env = dict(os.environ, PYTHONPATH=str(modules))
        script = "import dexmpc; print(dexmpc.__file__); print(dexmpc.data_directory())"
        module, data = run("python3", "-c", script, cwd=self.outside, env=env).split()
        self.assertTrue(pathlib.Path(module).is_relative_to(self.prefix), module)
        self.assertEqual(pathlib.Path(data), self.data)

    def test_every_library_is_a_target_of_the_package(self):
        targets = next(self.prefix.rglob("dexmpcTargets.cmake")).read_text()  # lib/ or lib/<multiarch>/
        exported = set(re.findall(r"add_library\(dexmpc::(\w+) ", targets))
        areas = {p.name for p in (REPO / "src" / "dexmpc").iterdir() if p.is_dir()}
        self.assertEqual(exported, areas | {"dexmpc"})

    def test_a_program_of_its_own_plans_what_dexmpc_plan_plans(self):
        consumer = pathlib.Path(self.tmp.name) / "consumer"
        run("cmake", "-S", REPO / "examples" / "consumer", "-B", consumer, f"-DCMAKE_PREFIX_PATH={self.prefix}")
        run("cmake", "--build", consumer)
        # its default task is the installed lift task; the build's own program plans the source's
        printed = run(consumer / "first_controls", cwd=self.outside).split()
        names, controls = printed[0::2], [float(c) for c in printed[1::2]]
        self.assertEqual(len(names), 12)
        self.assertEqual(names[:3], ["arm0_yaw", "arm0_thigh", "arm0_shin"])
        plan = pathlib.Path(self.tmp.name) / "plan.csv"
        run(BUILD / "dexmpc", "plan", REPO / LIFT, "--iterations", 10, "--threads", 2, "--out", plan)
        with open(plan) as f:
            first = next(csv.DictReader(f))
        self.assertEqual(controls, [float(f"{float(first[f'ctrl_{i}']):.6g}") for i in range(12)])


if __name__ == "__main__":
    unittest.main()
