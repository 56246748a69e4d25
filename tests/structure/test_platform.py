"""tools/check_platform.py: the platform's elements are found by name only in core/platform.cc."""
import tempfile
import unittest

from small_tree import REPO, write
import check_platform


class SmallTree(unittest.TestCase):
    """A tree whose platform.cc finds the elements and whose plant takes them from a Platform."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name
        write(self.root, "src/dexmpc/core/platform.cc",
              'int body = mj_name2id(m, mjOBJ_BODY, "object");\nauto arms = FindArms(m, path);\n')
        write(self.root, "src/dexmpc/core/sphere_cylinder_collision.cc",
              "mjfCollision& TableEntry() { return mjCOLLISIONFUNC[mjGEOM_SPHERE][mjGEOM_CYLINDER]; }\n")
        write(self.root, "src/dexmpc/experiments/plant.cc",
              "const int object = platform.object()->body;  // not by name\n"
              '// a comment may say mj_name2id(m, mjOBJ_BODY, "object")\n'
              'const int key = mj_name2id(m, mjOBJ_KEY, "home");\n')
        write(self.root, "tests/plant_test.cc",
              "TEST(Plant, Collides) {\n  SetSphereCylinderCollider(m.get(), SphereCylinderCollider::kMuJoCo);\n}\n")

    def tearDown(self):
        self.tmp.cleanup()

    def add(self, path, text):
        write(self.root, path, text)
        return check_platform.violations(self.root)

    def test_the_platform_and_a_plant_of_it_pass(self):
        self.assertEqual(check_platform.violations(self.root), [])

    def test_an_object_looked_up_by_name_elsewhere_is_named(self):
        found = self.add("src/dexmpc/estimation/mass.cc", 'int j = mj_name2id(m, mjOBJ_JOINT, "object");\n')
        self.assertEqual(len(found), 1)
        self.assertIn("src/dexmpc/estimation/mass.cc:1", found[0])

    def test_a_target_required_by_name_in_an_app_is_named(self):
        found = self.add("apps/dexmpc/command.cc", 'int t = RequireId(m, mjOBJ_BODY, "target", path);\n')
        self.assertEqual(len(found), 1)
        self.assertIn("apps/dexmpc/command.cc:1", found[0])

    def test_an_arm_search_outside_the_platform_is_named(self):
        found = self.add("python/bindings.cc", "const auto arms = FindArms(task.model.get(), task.path);\n")
        self.assertEqual(len(found), 1)
        self.assertIn("python/bindings.cc:1", found[0])

    def test_a_write_to_the_collision_table_elsewhere_is_named(self):
        found = self.add("src/dexmpc/world/world.cc", "mjCOLLISIONFUNC[2][5] = &Mine;\n")
        self.assertEqual(len(found), 1)
        self.assertIn("collision table", found[0])

    def test_a_static_initializer_that_sets_a_collider_is_named_in_tests_too(self):
        found = self.add("tests/common/collider.h",
                         "inline const bool kInstalled = (SetSphereCylinderCollider(nullptr, kAnalytic), true);\n")
        self.assertEqual(len(found), 1)
        self.assertIn("static initializer", found[0])


class ThisRepository(unittest.TestCase):
    def test_finds_the_platform_only_in_core_platform(self):
        self.assertEqual(check_platform.violations(REPO), [])


if __name__ == "__main__":
    unittest.main()
