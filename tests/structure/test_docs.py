"""tools/check_docs.py: a short README, no numbered stage of development outside docs/history.md,
and no link of README.md or docs/*.md to a file that does not exist."""
import tempfile
import unittest

from small_tree import REPO, write
import check_docs

# Built from parts so that this file itself names no stage.
STAGE_WORD = "sess" + "ion 4"
ISSUE_WORD = "Iss" + "ue 10"



class SmallTree(unittest.TestCase):
    """A README, two docs pages, an image and a source file, which a test then breaks."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name
        write(self.root, "README.md", "# x\n\n![plot](docs/images/plot.png)\n[robot](docs/robot.md#gains), "
                                      "[site](https://example.org/a.md), [top](#x)\n")
        write(self.root, "docs/robot.md", "The gains ([the plot](images/plot.png), [README](../README.md)).\n")
        write(self.root, "docs/images/plot.png", "")
        write(self.root, "src/dexmpc/net/link.cc", "int session = 1;  // the peer's session id\n")

    def tearDown(self):
        self.tmp.cleanup()

    def test_a_tidy_tree_passes(self):
        self.assertEqual(check_docs.violations(self.root), [])

    def test_a_long_readme_is_named(self):
        write(self.root, "README.md", "line\n" * (check_docs.README_MAX_LINES + 1))
        self.assertEqual(check_docs.violations(self.root),
                         ["README.md: 251 lines, more than 250: move the detail to docs/"])

    def test_a_stage_in_a_comment_is_named(self):
        write(self.root, "tests/world/arm_test.cc", f"// checks the arm\n// ({STAGE_WORD}: the gains)\n")
        problems = check_docs.violations(self.root)
        self.assertEqual(len(problems), 1, problems)
        self.assertTrue(problems[0].startswith("tests/world/arm_test.cc:2: names a stage"), problems)

    def test_an_issue_number_in_a_page_is_named_but_not_in_the_history(self):
        write(self.root, "docs/sweep.md", f"The ranges of {ISSUE_WORD}.\n")
        write(self.root, "docs/history.md", f"{ISSUE_WORD} asked for margin; {STAGE_WORD} measured it.\n")
        problems = check_docs.violations(self.root)
        self.assertEqual(len(problems), 1, problems)
        self.assertTrue(problems[0].startswith("docs/sweep.md:1: names a stage"), problems)

    def test_a_file_named_by_a_stage_is_named(self):
        write(self.root, "docs/images/sweep-push-" + STAGE_WORD.replace(" ", "") + ".png", "")
        problems = check_docs.violations(self.root)
        self.assertEqual(len(problems), 1, problems)
        self.assertIn("its name dates it by a stage", problems[0])

    def test_a_link_to_a_missing_file_is_named(self):
        write(self.root, "docs/robot.md", "See [the table](sweeps/push.md) and ![a plot](images/gone.png).\n")
        self.assertEqual(check_docs.violations(self.root),
                         ['docs/robot.md:1: the link "sweeps/push.md" names no file',
                          'docs/robot.md:1: the link "images/gone.png" names no file'])


class ThisTree(unittest.TestCase):
    def test_the_repository_keeps_its_documentation_tidy(self):
        self.assertEqual(check_docs.violations(REPO), [])
