#!/usr/bin/env python3
"""Tests of deploy/lint_tidy.py (CTest lint_tidy_key and lint_tidy_ledger, label lint).

  deploy/lint_tidy_test.py KeyTest      the key: the same for the presets' and checkouts'
                                        differences, new for every change that can change a result
  deploy/lint_tidy_test.py LedgerTest   the ledger on a temporary copy (clang-tidy and c++ run on
                                        a two-file unit): a clean unit is skipped, a unit whose
                                        header changed is checked again and its finding reported
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import lint_tidy  # noqa: E402

BASE = "clang-tidy version\0args\0"


class Tree:
    """A checkout at `root` with a unit components/x/src/a.cpp, its header and a generated header
    in the build directory that names its own path and makes its include guard of it (as
    Cyclone's do)."""

    def __init__(self, root: Path, build_name: str, header: str = "inline int f() { return 1; }\n"):
        self.root, self.build = root, root / "build" / build_name
        (root / "components/x/src").mkdir(parents=True, exist_ok=True)
        (root / "components/x/include").mkdir(parents=True, exist_ok=True)
        (self.build / "gen").mkdir(parents=True, exist_ok=True)
        if not (root / ".clang-tidy").exists():
            (root / ".clang-tidy").write_text("Checks: '-*,bugprone-*'\n")
        self.source = root / "components/x/src/a.cpp"
        self.source.write_text('#include "a.hpp"\n#include "g.h"\nint main() { return f() + g(); }\n')
        self.header = root / "components/x/include/a.hpp"
        self.header.write_text(header)
        guard = "DDSC_" + re.sub(r"[^A-Za-z0-9]", "_", f"{self.build}/gen/g.h").upper()
        (self.build / "gen/g.h").write_text(f"// File name: {self.build}/gen/g.h\n#ifndef {guard}\n#define {guard}\n"
                                            f"inline int g() {{ return 2; }}\n#endif /* {guard} */\n")

    def entry(self, flags: str) -> dict:
        return {"directory": str(self.build), "file": str(self.source),
                "command": f"/usr/bin/c++ -DFMT_SHARED -DSRC_DIR=\\\"{self.root}\\\" -I{self.root}/components/x/include "
                           f"-isystem {self.build}/gen {flags} -std=c++20 -o components/x/a.cpp.o -c {self.source}"}

    def key(self, flags: str, files=None) -> str:
        lint_tidy._file_hashes.clear()
        files = files if files is not None else [str(self.header), "gen/g.h", "/usr/include/stdc-predef.h"]
        return lint_tidy.unit_key(BASE, self.entry(flags), self.build, files, self.root)


DEFAULT = "-O2 -g -DNDEBUG -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor"  # preset default
CI = "-O2 -DNDEBUG -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Werror"  # preset ci


class KeyTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.tree = Tree(Path(self.tmp.name) / "checkout", "default")
        self.key = self.tree.key(DEFAULT)

    def tearDown(self):
        self.tmp.cleanup()

    def test_same_for_the_ci_preset_in_another_checkout(self):
        other = Tree(Path(self.tmp.name) / "elsewhere/antiswing", "ci")
        self.assertEqual(other.key(CI), self.key)

    def test_independent_of_debug_warning_flags_and_optimisation_level(self):
        t = self.tree
        self.assertEqual(t.key("-O2 -DNDEBUG"), self.key)
        self.assertEqual(t.key("-O3 -g3 -gsplit-dwarf -DNDEBUG -Wno-unused -Werror -Wall"), self.key)
        self.assertEqual(t.key("-O1 -DNDEBUG"), self.key)
        self.assertEqual(t.key("-O0 -O2 -DNDEBUG"), self.key)  # the last -O counts

    def test_order_of_the_header_list_does_not_matter(self):
        t = self.tree
        self.assertEqual(t.key(DEFAULT, ["/usr/include/stdc-predef.h", "gen/g.h", str(t.header), str(t.header)]),
                         self.key)

    def test_depends_on_a_header_content(self):
        self.tree.header.write_text("inline int f() { return 3; }\n")
        self.assertNotEqual(self.tree.key(DEFAULT), self.key)

    def test_depends_on_a_generated_header_content(self):
        (self.tree.build / "gen/g.h").write_text("inline int g() { return 4; }\n")
        self.assertNotEqual(self.tree.key(DEFAULT), self.key)

    def test_depends_on_the_header_list(self):
        self.assertNotEqual(self.tree.key(DEFAULT, [str(self.tree.header)]), self.key)

    def test_depends_on_a_missing_header(self):
        self.tree.header.unlink()
        self.assertNotEqual(self.tree.key(DEFAULT), self.key)

    def test_depends_on_defines_and_other_flags(self):
        t = self.tree
        self.assertNotEqual(t.key(DEFAULT + " -DFOO"), self.key)
        self.assertNotEqual(t.key("-O2 -g -Wall"), self.key)  # without -DNDEBUG
        self.assertNotEqual(t.key(DEFAULT + " -UNDEBUG"), self.key)
        self.assertNotEqual(t.key(DEFAULT + " -Wp,-D_FORTIFY_SOURCE=2"), self.key)
        self.assertNotEqual(t.key(DEFAULT + " -Werror=vla"), self.key)
        self.assertNotEqual(t.key(DEFAULT + " -fno-exceptions"), self.key)
        self.assertNotEqual(t.key(DEFAULT.replace("-O2", "-O0")), self.key)  # no __OPTIMIZE__
        self.assertNotEqual(t.key(DEFAULT.replace("-O2", "-Os")), self.key)  # __OPTIMIZE_SIZE__
        self.assertNotEqual(t.key(DEFAULT.replace("-O2", "-Ofast")), self.key)  # __FAST_MATH__

    def test_depends_on_the_clang_tidy_configuration(self):
        t = self.tree
        (t.root / ".clang-tidy").write_text("Checks: '-*,bugprone-*,performance-*'\n")
        changed = t.key(DEFAULT)
        self.assertNotEqual(changed, self.key)
        (t.root / "components/x/.clang-tidy").write_text("Checks: '-*'\n")  # nearer the unit
        self.assertNotEqual(t.key(DEFAULT), changed)

    def test_depends_on_the_version_and_arguments(self):
        entry, files = self.tree.entry(DEFAULT), [str(self.tree.header)]
        a = lint_tidy.unit_key(BASE, entry, self.tree.build, files, self.tree.root)
        b = lint_tidy.unit_key("clang-tidy version 2\0args\0", entry, self.tree.build, files, self.tree.root)
        self.assertNotEqual(a, b)

    def test_paths_are_replaced_only_as_whole_components(self):
        build = Path("/a/b/build")
        self.assertEqual(lint_tidy.normalise("-I/a/b/build/gen -I/a/b/buildx", build, Path("/a/b")),
                         "-I<build>/gen -I<root>/buildx")


def run(root: Path, *args, cache: Path, path_prefix: str = ""):
    env = dict(os.environ, ANTISWING_LINT_CACHE_DIR=str(cache))
    if path_prefix:
        env["PATH"] = path_prefix + os.pathsep + env["PATH"]
    env.pop("ANTISWING_LINT_LEDGER", None)
    proc = subprocess.run([sys.executable, str(root / "deploy/lint_tidy.py"), *args], cwd=root, env=env,
                          capture_output=True, text=True)
    return proc.returncode, proc.stdout + proc.stderr


class LedgerTest(unittest.TestCase):
    """The real script and clang-tidy on a copy: lint_tidy.py and .clang-tidy of this checkout,
    one unit (no Ninja build: its header list comes from `c++ -M`)."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = Path(self.tmp.name) / "checkout"
        (self.root / "deploy").mkdir(parents=True)
        shutil.copy(HERE / "lint_tidy.py", self.root / "deploy/lint_tidy.py")
        shutil.copy(HERE.parent / ".clang-tidy", self.root / ".clang-tidy")
        self.tree = Tree(self.root, "default")
        self.write_db(self.tree)
        self.n = 0

    def tearDown(self):
        self.tmp.cleanup()

    def write_db(self, tree):
        (tree.build / "compile_commands.json").write_text(json.dumps([tree.entry(DEFAULT)]))

    def cache(self) -> Path:
        self.n += 1
        return Path(self.tmp.name) / f"cache{self.n}"  # a fresh user cache: only the ledger is known

    def test_clean_unit_skipped_and_changed_header_checked(self):
        rc, out = run(self.root, "--ledger", "build/default", "components", cache=self.cache())
        self.assertEqual(rc, 0, out)
        self.assertIn("0 skipped by the ledger", out)
        self.assertIn("1 to run", out)
        ledger = (self.root / "deploy/tidy_ledger.txt").read_text()
        self.assertRegex(ledger, r"\n[0-9a-f]{64} components/x/src/a.cpp\n")

        rc, out = run(self.root, "build/default", "components", cache=self.cache())
        self.assertEqual(rc, 0, out)
        self.assertIn("1 skipped by the ledger", out)
        self.assertIn("0 to run", out)

        # The same checkout copied elsewhere, with its own build directory named like the CI one.
        other = Path(self.tmp.name) / "other/clone"
        shutil.copytree(self.root, other)
        shutil.rmtree(other / "build")
        clone = Tree(other, "ci")
        (clone.build / "compile_commands.json").write_text(json.dumps([clone.entry(CI)]))
        rc, out = run(other, "build/ci", "components", cache=self.cache())
        self.assertEqual(rc, 0, out)
        self.assertIn("1 skipped by the ledger", out)

        # A finding in the header: the unit's key is new, it is checked, the finding fails the run.
        self.tree.header.write_text("inline int *f() { return 0; }\n")
        self.tree.source.write_text('#include "a.hpp"\n#include "g.h"\nint main() { return f() == nullptr; }\n')
        rc, out = run(self.root, "build/default", "components", cache=self.cache())
        self.assertEqual(rc, 1, out)
        self.assertIn("0 skipped by the ledger, 0 skipped by the cache, 1 to run", out)
        self.assertIn("modernize-use-nullptr", out)

        # Rewriting the ledger does not record the unit with the finding.
        rc, out = run(self.root, "--ledger", "build/default", "components", cache=self.cache())
        self.assertEqual(rc, 1, out)
        self.assertNotIn("components/x/src/a.cpp", (self.root / "deploy/tidy_ledger.txt").read_text())

    def test_changed_define_checked_again(self):
        rc, out = run(self.root, "--ledger", "build/default", "components", cache=self.cache())
        self.assertEqual(rc, 0, out)
        e = self.tree.entry(DEFAULT)
        e["command"] = e["command"].replace("-DNDEBUG", "-DNDEBUG -DEXTRA=1")
        (self.tree.build / "compile_commands.json").write_text(json.dumps([e]))
        rc, out = run(self.root, "build/default", "components", cache=self.cache())
        self.assertEqual(rc, 0, out)
        self.assertIn("0 skipped by the ledger, 0 skipped by the cache, 1 to run", out)

    def test_unit_changed_during_its_run_not_recorded(self):
        # A stand-in clang-tidy that passes the unit but edits its header meanwhile.
        bin_dir = Path(self.tmp.name) / "bin"
        bin_dir.mkdir()
        fake = bin_dir / "clang-tidy"
        fake.write_text(f'#!/bin/sh\n[ "$1" = --version ] && {{ echo fake 1; exit 0; }}\n'
                        f'echo "// edited" >> "{self.tree.header}"\n')
        fake.chmod(0o755)
        cache = self.cache()
        rc, out = run(self.root, "--ledger", "build/default", "components", cache=cache, path_prefix=str(bin_dir))
        self.assertEqual(rc, 0, out)
        self.assertIn("components/x/src/a.cpp changed during its run: not recorded as clean", out)
        self.assertNotIn("components/x/src/a.cpp", (self.root / "deploy/tidy_ledger.txt").read_text())
        self.assertEqual(list(cache.iterdir()), [])


if __name__ == "__main__":
    unittest.main()
