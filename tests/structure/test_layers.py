"""tools/check_layers.py: the tree's libraries include only what they link, with no cycles."""
import tempfile
import unittest

from small_tree import REPO, write
import check_layers


class SmallTree(unittest.TestCase):
    """A tree of three areas, core <- robot <- estimation, that a test then breaks."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name
        self.cmake = ("dexmpc_area(core mujoco::mujoco)\n"
                      "dexmpc_area(robot dexmpc_core)\n"
                      "dexmpc_area(estimation dexmpc_robot Eigen3::Eigen)\n")
        write(self.root, "src/dexmpc/core/model.h", "#pragma once\n")
        write(self.root, "src/dexmpc/robot/arm.h", '#include "dexmpc/core/model.h"\n')
        write(self.root, "src/dexmpc/estimation/filter.cc",
              '#include "dexmpc/robot/arm.h"\n#include "dexmpc/core/model.h"  // through robot\n')

    def tearDown(self):
        self.tmp.cleanup()

    def check(self):
        write(self.root, "CMakeLists.txt", self.cmake)
        return check_layers.violations(self.root)

    def test_a_layered_tree_passes(self):
        self.assertEqual(self.check(), [])

    def test_an_include_the_area_does_not_link_is_named(self):
        write(self.root, "src/dexmpc/robot/arm.cc", '#include "dexmpc/estimation/filter.h"\n')
        problems = self.check()
        self.assertTrue(any("src/dexmpc/robot/arm.cc" in p and "dexmpc/estimation/" in p for p in problems), problems)
        self.assertTrue(any("include each other" in p for p in problems), problems)

    def test_a_link_cycle_is_named(self):
        self.cmake = self.cmake.replace("dexmpc_area(robot dexmpc_core)", "dexmpc_area(robot dexmpc_core dexmpc_estimation)")
        self.assertIn("CMakeLists.txt: dexmpc_robot links itself through its dependencies", self.check())

    def test_a_folder_without_its_library_is_named(self):
        write(self.root, "src/dexmpc/sweep/spec.h", "#pragma once\n")
        self.assertIn("src/dexmpc/sweep: a folder without its dexmpc_area() in CMakeLists.txt", self.check())


class ThisTree(unittest.TestCase):
    def test_the_repository_is_layered(self):
        self.assertEqual(check_layers.violations(REPO), [])


if __name__ == "__main__":
    unittest.main()
