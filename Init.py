# SPDX-License-Identifier: GPL-3.0-or-later
# DNurbs start-up, App level: run by FreeCAD and freecadcmd before any document opens.
# FreeCAD exec()s this file: there is no __file__, and names defined here are not
# globals of any module, so keep it to registrations.

import FreeCAD

# The non-GUI test suite: `freecadcmd -t tests.freecad_suite` and the Test workbench
# (tests/freecad_suite.py collects every tests/**/test_*.py outside tests/gui/).
FreeCAD.__unit_test__ += ["tests.freecad_suite"]
