# SPDX-License-Identifier: GPL-3.0-or-later
"""Running a script file under freecadcmd or the GUI (the demos and examples).

FreeCAD reports a script's exit status only through SystemExit under freecadcmd,
and the GUI window stays open after a script unless the process exits: both are
handled here once.
"""

import os
import sys

import FreeCAD


def run_and_exit(prefix, job):
    """Run ``job()`` (returns lines saying what it did), print them as
    "prefix: line", or the error's message (not a traceback: make shows it and
    stops), and end the process with status 0 or 1."""
    try:
        lines = job()
    except Exception as error:  # noqa: BLE001 - any failure ends the script with its message
        print("%s: failed: %s" % (prefix, error), file=sys.stderr, flush=True)
        code = 1
    else:
        print("\n".join("%s: %s" % (prefix, line) for line in lines), flush=True)
        code = 0
    if FreeCAD.GuiUp:
        sys.stdout.flush()
        os._exit(code)  # the window would otherwise stay open
    sys.exit(code)
