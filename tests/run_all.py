#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Run the DNurbs tests: ctest, the freecadcmd suite and the GUI tests under Xvfb.

    /usr/bin/python3 tests/run_all.py                 everything (what `make test` runs)
    /usr/bin/python3 tests/run_all.py TEST...         only these: files such as
        tests/features/test_state.py or dotted names such as
        tests.features.test_state.TestStateMixin.test_round_trip; names under
        tests/gui/ run in the GUI, the others under freecadcmd.

Every run uses a fresh temporary FreeCAD user folder (FREECAD_USER_DATA and
FREECAD_USER_HOME) with this checkout linked into its Mod folder, so the user's
own settings and add-ons take no part. Logs go to build/test-logs/; the run
fails if any step fails or if any FreeCAD log contains "Traceback".
Set DNURBS_KEEP_TMP=1 to keep the temporary folder.
"""

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD_DIR = os.path.join(ROOT_DIR, "build")
LOG_DIR = os.path.join(BUILD_DIR, "test-logs")
SUITE_NAME = "tests.freecad_suite"  # registered in FreeCAD.__unit_test__ by Init.py
GUI_RUNNER = os.path.join(ROOT_DIR, "tests", "gui_runner.py")

# Wall-clock limits per step: a hung FreeCAD (a modal dialog under Xvfb, a
# deadlock) must fail the run, not stall it.
CTEST_TIMEOUT_S = 900
FREECADCMD_TIMEOUT_S = 900
GUI_TIMEOUT_S = 900

# Skipping the Start page makes the GUI start in about 6 s instead of 16 s.
USER_CFG = """<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<FCParameters>
  <FCParamGroup Name="Root">
    <FCParamGroup Name="BaseApp">
      <FCParamGroup Name="Preferences">
        <FCParamGroup Name="General">
          <FCText Name="AutoloadModule">NoneWorkbench</FCText>
        </FCParamGroup>
      </FCParamGroup>
    </FCParamGroup>
  </FCParamGroup>
</FCParameters>
"""


class StepResult:
    """Outcome of one step: how many tests ran and whether all passed."""

    def __init__(self, name, ok, tests=0, note=""):
        self.name, self.ok, self.tests, self.note = name, ok, tests, note


def log_path(name):
    return os.path.join(LOG_DIR, name)


def make_sandbox():
    """A temporary FreeCAD user folder with this checkout as its only add-on."""
    top = tempfile.mkdtemp(prefix="dnurbs-test-")
    data, home, temp = (os.path.join(top, d) for d in ("data", "home", "tmp"))
    for d in (os.path.join(data, "Mod"), home, temp):
        os.makedirs(d)
    os.symlink(ROOT_DIR, os.path.join(data, "Mod", "DNurbs"))
    with open(os.path.join(home, "user.cfg"), "w") as f:
        f.write(USER_CFG)
    env = dict(os.environ)
    env.update({
        # FreeCAD 0.20 ignores these silently unless the folders exist (made above).
        "FREECAD_USER_DATA": data,
        "FREECAD_USER_HOME": home,
        "FREECAD_USER_TEMP": temp,
        "DNURBS_TEST_TMP": temp,
        "QTWEBENGINE_CHROMIUM_FLAGS": "--no-sandbox",  # the GUI runs as root in CI
        "PYTHONDONTWRITEBYTECODE": "1",
    })
    return top, env


def run_logged(cmd, env, log_name, timeout):
    """Run cmd with stdout and stderr into build/test-logs/<log_name>; return the exit code."""
    with open(log_path(log_name), "w") as log:
        log.write("$ " + " ".join(cmd) + "\n")
        log.flush()
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env,
                                cwd=ROOT_DIR, start_new_session=True)
        try:
            return proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 9)
            proc.wait()
            log.write(f"\n*** killed after {timeout} s ***\n")
            return -9


def tail(log_name, lines=40):
    with open(log_path(log_name), errors="replace") as f:
        return "".join(f.readlines()[-lines:])


# --- step 1: C++ unit tests -----------------------------------------------------------

def solver_has_test_sources():
    tests_dir = os.path.join(ROOT_DIR, "solver_cpp", "tests")
    return os.path.isdir(tests_dir) and any(n.endswith(".cpp") for n in os.listdir(tests_dir))


def run_ctest(env):
    if not os.path.exists(os.path.join(BUILD_DIR, "CTestTestfile.cmake")):
        return StepResult("ctest", False, note="build/ is not configured: run make build")
    listing = subprocess.run(["ctest", "--test-dir", BUILD_DIR, "-N"], capture_output=True,
                             text=True, env=env)
    match = re.search(r"Total Tests:\s*(\d+)", listing.stdout)
    count = int(match.group(1)) if match else 0
    if count == 0:
        if solver_has_test_sources():
            return StepResult("ctest", False,
                              note="solver_cpp/tests has sources but ctest lists no test")
        return StepResult("ctest", True, note="skipped: solver_cpp has no C++ tests yet")
    code = run_logged(["ctest", "--test-dir", BUILD_DIR, "--output-on-failure",
                       "--no-tests=error", "-j2"], env, "ctest.log", CTEST_TIMEOUT_S)
    return StepResult("ctest", code == 0, count, "" if code == 0 else tail("ctest.log"))


# --- step 2: freecadcmd suite -------------------------------------------------------

def unittest_count(log_name):
    with open(log_path(log_name), errors="replace") as f:
        found = re.findall(r"^Ran (\d+) tests? in", f.read(), re.M)
    return sum(int(n) for n in found)


def run_freecadcmd(env, names):
    """One freecadcmd per name; `freecadcmd -t NAME` exits 1 when a test fails (0.20.2)."""
    codes, count, notes = [], 0, []
    for index, name in enumerate(names):
        stem = "freecadcmd" if len(names) == 1 else f"freecadcmd-{index}"
        code = run_logged(["freecadcmd", "-t", name, "--log-file", log_path(stem + "-freecad.log")],
                          env, stem + ".log", FREECADCMD_TIMEOUT_S)
        ran = unittest_count(stem + ".log")
        codes.append(code)
        count += ran
        if code != 0 or ran == 0:
            notes.append(f"{name}: exit code {code}, {ran} tests ran\n" + tail(stem + ".log"))
    return StepResult("freecadcmd", not notes, count, "\n".join(notes))


# --- step 3: GUI tests under Xvfb ---------------------------------------------------

def run_gui(env, names, sandbox):
    result_file = os.path.join(sandbox, "gui-result.json")
    env = dict(env, DNURBS_GUI_RESULT=result_file, DNURBS_GUI_TESTS=" ".join(names),
               DNURBS_GUI_REPORT=log_path("gui-tests.log"))
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", "freecad", GUI_RUNNER,
           "--log-file", log_path("gui-freecad.log")]
    code = run_logged(cmd, env, "gui.log", GUI_TIMEOUT_S)
    if not os.path.exists(result_file):
        return StepResult("gui", False, note=f"the GUI runner wrote no result (exit code {code})\n"
                          + tail("gui.log"))
    with open(result_file) as f:
        result = json.load(f)
    ok = code == 0 and result["ok"] and result["run"] > 0
    note = "" if ok else (f"exit code {code}, result {result}\n" + tail("gui-tests.log", 60))
    return StepResult("gui", ok, result["run"], note)


# --- step 4: no Traceback in any FreeCAD log ----------------------------------------

def traceback_lines():
    """(log, line number, text) of every line mentioning Traceback in a FreeCAD log."""
    hits = []
    for name in sorted(os.listdir(LOG_DIR)):
        if not name.endswith(".log") or name == "ctest.log":
            continue
        with open(log_path(name), errors="replace") as f:
            lines = f.readlines()
        for number, line in enumerate(lines, 1):
            if "Traceback" in line:
                context = "".join(lines[number - 1:number + 6])
                hits.append((name, number, context))
    return hits


def check_tracebacks():
    hits = traceback_lines()
    if not hits:
        return StepResult("no Traceback in logs", True)
    text = "\n".join(f"build/test-logs/{n}:{k}:\n{c}" for n, k, c in hits)
    return StepResult("no Traceback in logs", False, note=text)


# --- selection of tests ---------------------------------------------------------------

def dotted(name):
    """tests/features/test_state.py -> tests.features.test_state (dotted names pass through)."""
    if name.endswith(".py") or os.sep in name:
        path = os.path.relpath(os.path.abspath(name), ROOT_DIR)
        return path[:-3].replace(os.sep, ".") if path.endswith(".py") else path.replace(os.sep, ".")
    return name


def split_selection(args):
    names = [dotted(a) for a in args]
    gui = [n for n in names if n == "tests.gui" or n.startswith("tests.gui.")]
    return [n for n in names if n not in gui], gui


def announce(result):
    status = "ok" if result.ok else "FAILED"
    note = f" - {result.note.splitlines()[0]}" if result.ok and result.note else ""
    print(f"tests: {result.name}: {status} ({result.tests} tests){note}", flush=True)


def steps(args, env, sandbox):
    """The steps to run, in order, as callables returning a StepResult."""
    if not args:
        return [lambda: run_ctest(env), lambda: run_freecadcmd(env, [SUITE_NAME]),
                lambda: run_gui(env, [], sandbox)]
    app_names, gui_names = split_selection(args)
    chosen = []
    if app_names:
        chosen.append(lambda: run_freecadcmd(env, app_names))
    if gui_names:
        chosen.append(lambda: run_gui(env, gui_names, sandbox))
    return chosen


def main(args):
    started = time.monotonic()
    os.makedirs(LOG_DIR, exist_ok=True)
    for name in os.listdir(LOG_DIR):
        os.remove(log_path(name))
    sandbox, env = make_sandbox()
    print(f"tests: FreeCAD user folder {sandbox}, logs in build/test-logs/", flush=True)
    results = []
    try:
        for step in steps(args, env, sandbox) + [check_tracebacks]:
            results.append(step())
            announce(results[-1])
    finally:
        if os.environ.get("DNURBS_KEEP_TMP") != "1":
            shutil.rmtree(sandbox, ignore_errors=True)
    failed = [r for r in results if not r.ok]
    for r in failed:
        print(f"\n===== {r.name} FAILED =====\n{r.note}", file=sys.stderr)
    total = sum(r.tests for r in results)
    summary = ", ".join(f"{r.name} {r.tests}" for r in results if r.tests)
    verdict = "FAILED" if failed else "passed"
    elapsed = time.monotonic() - started
    print(f"\ntests: {verdict}: {total} tests ({summary}) in {elapsed:.0f} s", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
