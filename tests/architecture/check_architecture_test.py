#!/usr/bin/env python3
"""The architecture check refuses each kind of drift it is meant to catch (tiny trees)."""
import pathlib
import subprocess
import sys
import tempfile
import unittest

CHECK = pathlib.Path(__file__).with_name("check_architecture.py")

DOC = """# test
## Dependencies
| part | what it is | includes |
| --- | --- | --- |
| `low/` | the bottom | — |
| `top/` | the top | `low/` |
"""


class ArchitectureCheck(unittest.TestCase):
    def tree(self, files):
        root = pathlib.Path(self.enterContext(tempfile.TemporaryDirectory()))
        base = {
            "docs/architecture.md": DOC,
            "README.md": "## Layout\n| `low/` | x |\n| `top/` | y |\n",
            "low/README.md": "",
            "top/README.md": "",
            "low/a.hpp": "#pragma once\n",
            "top/b.cpp": '#include "low/a.hpp"\n',
        }
        base.update(files)
        for name, text in base.items():
            if text is None:
                continue
            (root / name).parent.mkdir(parents=True, exist_ok=True)
            (root / name).write_text(text)
        return subprocess.run([sys.executable, CHECK, root], capture_output=True, text=True)

    def test_a_tree_as_drawn_passes(self):
        self.assertEqual(self.tree({}).returncode, 0)

    def test_an_include_against_the_arrows_fails(self):
        run = self.tree({"low/c.cpp": '#include "top/d.hpp"\n', "top/d.hpp": ""})
        self.assertEqual(run.returncode, 1)
        self.assertIn("low/ -> top/ is no arrow", run.stdout)

    def test_an_arrow_without_an_include_fails(self):
        run = self.tree({"top/b.cpp": "int x;\n"})
        self.assertEqual(run.returncode, 1)
        self.assertIn("arrow top/ -> low/ has no include", run.stdout)

    def test_a_missing_part_or_readme_fails(self):
        run = self.tree({"top/README.md": None, "top/b.cpp": None})
        self.assertEqual(run.returncode, 1)
        self.assertIn("part top/ is not a folder", run.stdout)

    def test_sources_outside_every_part_fail(self):
        run = self.tree({"other/e.cpp": ""})
        self.assertEqual(run.returncode, 1)
        self.assertIn("other/e.cpp: its folder is in no row", run.stdout)

    def test_a_layout_row_without_its_folder_fails(self):
        run = self.tree({"README.md": "## Layout\n| `gone/` | z |\n"})
        self.assertEqual(run.returncode, 1)
        self.assertIn("names gone/", run.stdout)


if __name__ == "__main__":
    unittest.main()
