# SPDX-License-Identifier: GPL-3.0-or-later
"""Run the GUI tests inside the FreeCAD window; started by tests/run_all.py as

    xvfb-run -a -s "-screen 0 1280x1024x24" freecad tests/gui_runner.py

FreeCAD runs this file as a macro once the main window is up (its __name__ is
"gui_runner", not "__main__"). Environment:
  DNURBS_GUI_TESTS   dotted test names, space-separated; empty = all of tests/gui/
  DNURBS_GUI_RESULT  JSON file written at the end: run, failures, errors, skipped, ok
  DNURBS_GUI_REPORT  text report of the unittest run
The process ends with os._exit(): status 0 when every test passed, 1 otherwise.
"""

import json
import os
import sys
import traceback
import unittest

ROOT_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load(names):
    loader = unittest.TestLoader()
    if names:
        return loader.loadTestsFromNames(names)
    return loader.discover(os.path.join(ROOT_DIR, "tests", "gui"), pattern="test_*.py",
                           top_level_dir=ROOT_DIR)


def run():
    names = os.environ.get("DNURBS_GUI_TESTS", "").split()
    with open(os.environ["DNURBS_GUI_REPORT"], "w") as report:
        result = unittest.TextTestRunner(stream=report, verbosity=2).run(load(names))
    return {"run": result.testsRun, "failures": len(result.failures),
            "errors": len(result.errors), "skipped": len(result.skipped),
            "ok": result.wasSuccessful()}


def main():
    try:
        outcome = run()
    except BaseException:  # report, never hang the window
        outcome = {"run": 0, "failures": 0, "errors": 1, "skipped": 0, "ok": False,
                   "runner_error": traceback.format_exc()}
    with open(os.environ["DNURBS_GUI_RESULT"], "w") as f:
        json.dump(outcome, f)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0 if outcome["ok"] else 1)


main()
