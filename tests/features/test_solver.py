# SPDX-License-Identifier: GPL-3.0-or-later
"""features/_solver.py: without the compiled module the workbench still loads, and using
a feature gives the one clear message, no traceback.

Runs a separate freecadcmd on a copy of the add-on without DNurbsWorkbench/_dnurbs*.so,
in its own user folder, and reads what it prints.
"""

import os
import shutil
import subprocess
import textwrap
import unittest

import FreeCAD

import DNurbsWorkbench as dn
from DNurbsWorkbench import samples

from tests.support.documents import DocumentTestMixin
from tests.support.paths import ROOT_DIR, scratch_dir

MESSAGE = "DNurbs solver not built: run make"
ADDON_PARTS = ("Init.py", "InitGui.py", "package.xml", "resources", "tests")


def unbuilt_addon(top):
    """<top>/data/Mod/DNurbs: this add-on without its compiled module; returns the data dir."""
    data = os.path.join(top, "data")
    addon = os.path.join(data, "Mod", "DNurbs")
    os.makedirs(addon)
    for part in ADDON_PARTS:
        source = os.path.join(ROOT_DIR, part)
        copy = shutil.copytree if os.path.isdir(source) else shutil.copy
        copy(source, os.path.join(addon, part))
    shutil.copytree(os.path.join(ROOT_DIR, "DNurbsWorkbench"), os.path.join(addon, "DNurbsWorkbench"),
                    ignore=shutil.ignore_patterns("_dnurbs*.so", "__pycache__"))
    return data


SCRIPT = """
import FreeCAD
import DNurbsWorkbench as dn
from DNurbsWorkbench import samples
print("IMPORTED", dn.__file__, flush=True)
print("AVAILABLE", dn.solver.available(), flush=True)
try:
    dn.makeSculpt(None)
except ValueError as error:
    print("REFUSED-BAD-SOURCE", error, flush=True)
doc = FreeCAD.newDocument("Unbuilt")
patch = doc.addObject("Part::Feature", "Patch")
patch.Shape = samples.sample_shape("wavy_patch.brep")
try:
    dn.makeSculpt(patch)
except dn.solver.SolverNotBuilt as error:
    print("REFUSED", error, flush=True)
print("OBJECTS", [o.Name for o in doc.Objects], flush=True)
doc = FreeCAD.openDocument({saved!r})
sculpt = doc.getObject("Sculpt")
sculpt.touch()
doc.recompute()
print("VALID", sculpt.isValid(), flush=True)
print("STATUS", sculpt.getStatusString(), flush=True)
"""


class TestSolverNotBuilt(DocumentTestMixin, unittest.TestCase):

    def saved_sculpt_document(self):
        """A document with a working D-NURBS surface, saved by this (built) FreeCAD."""
        patch = self.doc.addObject("Part::Feature", "Patch")
        patch.Shape = samples.sample_shape("wavy_patch.brep")
        dn.makeSculpt(patch)
        self.doc.recompute()
        path = os.path.join(scratch_dir("saved-"), "sculpt.FCStd")
        self.doc.saveAs(path)
        return path

    def test_loads_and_refuses_with_one_clear_message(self):
        top = scratch_dir("unbuilt-")
        env = dict(os.environ, FREECAD_USER_DATA=unbuilt_addon(top))
        script = os.path.join(top, "use_unbuilt.py")
        with open(script, "w") as f:
            f.write(textwrap.dedent(SCRIPT.format(saved=self.saved_sculpt_document())))
        done = subprocess.run(["freecadcmd", script], stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True, env=env, timeout=120)
        out = done.stdout
        self.assertIn(f"IMPORTED {top}", out)
        self.assertIn("AVAILABLE False", out)
        self.assertIn("REFUSED-BAD-SOURCE makeSculpt: the source must be", out)
        self.assertIn(f"REFUSED {MESSAGE}", out)
        self.assertIn("OBJECTS ['Patch']", out)  # nothing half-made
        self.assertIn("VALID False", out)
        self.assertIn(f"STATUS {MESSAGE}", out)
        self.assertNotIn("Traceback", out)


if __name__ == "__main__":
    unittest.main()
