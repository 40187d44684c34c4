# SPDX-License-Identifier: GPL-3.0-or-later
"""Where the workbench's files are.

FreeCAD exec()s Init.py and InitGui.py without ``__file__``, so everything that
needs a file (icons, sample parts) asks this module, which is imported normally.
The checkout is linked as a whole into FreeCAD's Mod folder, so ``resources/`` is
the package's sibling.
"""

import os

PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
ROOT_DIR = os.path.dirname(PACKAGE_DIR)
RESOURCES_DIR = os.path.join(ROOT_DIR, "resources")
ICONS_DIR = os.path.join(RESOURCES_DIR, "icons")
SAMPLES_DIR = os.path.join(RESOURCES_DIR, "samples")


def icon_path(file_name):
    """Absolute path of ``resources/icons/<file_name>``, e.g. ``icon_path("DNurbs_Round.svg")``."""
    return os.path.join(ICONS_DIR, file_name)


def sample_path(file_name):
    """Absolute path of ``resources/samples/<file_name>``, a sample part shipped with the workbench."""
    return os.path.join(SAMPLES_DIR, file_name)
