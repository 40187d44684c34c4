# SPDX-License-Identifier: GPL-3.0-or-later
"""Where the tests find the checkout, the system interpreter and scratch space."""

import os
import tempfile

ROOT_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SYSTEM_PYTHON = "/usr/bin/python3"  # the interpreter FreeCAD embeds
FREECAD_LIB_DIR = "/usr/lib/freecad/lib"


def scratch_dir(prefix="dnurbs-"):
    """A new empty folder inside the run's temporary folder (tests/run_all.py sets
    DNURBS_TEST_TMP), or inside the system's when a test runs on its own."""
    return tempfile.mkdtemp(prefix=prefix, dir=os.environ.get("DNURBS_TEST_TMP"))
