# SPDX-License-Identifier: GPL-3.0-or-later
#
# DNurbs: build, install and test the FreeCAD workbench.
#
#   make demo        install what is missing, build, link into FreeCAD, run the demo
#   make test        the same, then every test (C++, freecadcmd, GUI under Xvfb)
#   make install     link this checkout into FreeCAD's user Mod folder
#   make uninstall   remove that link
#   make bench       run every bench/*.py (each prints JSON)
#   make test-one T=tests/features/test_state.py   one test file (or dotted name)
#   make clean       remove build/, out/ and the compiled module
#
# A second run is incremental: packages are only checked, CMake configures
# once into build/, and the link is only re-made when it points elsewhere.

# FreeCAD 0.20.2 on Debian 12 embeds this interpreter; the python3 first on
# PATH may be another build whose modules FreeCAD cannot load.
PYTHON     := /usr/bin/python3
FREECADCMD := freecadcmd
BUILD_DIR  := build
JOBS       := 2
CMAKE_FLAGS := -DPython3_EXECUTABLE=$(PYTHON) -DCMAKE_BUILD_TYPE=Release

DEBIAN_PACKAGES := freecad-python3 cmake g++ make libeigen3-dev libcgal-dev \
	pybind11-dev python3-pybind11 python3-scipy python3-pytest python3-matplotlib \
	libgtest-dev xvfb xauth

ADDON_NAME := DNurbs
REPO_DIR   := $(abspath .)

.PHONY: all deps build install uninstall test test-one demo bench clean

all: build

# --- Debian packages ---------------------------------------------------------
deps:
	@command -v dpkg-query >/dev/null 2>&1 || { \
	  echo "deps: dpkg-query not found; this Makefile targets Debian 12" >&2; exit 1; }; \
	missing=""; \
	for p in $(DEBIAN_PACKAGES); do \
	  dpkg-query -W -f='$${db:Status-Status}\n' "$$p" 2>/dev/null | grep -qx installed \
	    || missing="$$missing $$p"; \
	done; \
	if [ -z "$$missing" ]; then echo "deps: all Debian packages present"; exit 0; fi; \
	if [ "$$(id -u)" -eq 0 ]; then \
	  echo "deps: installing$$missing"; \
	  apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y $$missing; \
	else \
	  echo "deps: missing Debian packages:$$missing" >&2; \
	  echo "deps: run this, then make again:" >&2; \
	  echo "  sudo apt-get update && sudo apt-get install -y$$missing" >&2; \
	  exit 1; \
	fi

# --- C++ build ---------------------------------------------------------------
# Configure once; configure again only when the top-level CMakeLists.txt
# changes or the solver sources appear (cmake --build handles every other
# change to CMake files itself).
$(BUILD_DIR)/.configured: CMakeLists.txt $(wildcard solver_cpp/CMakeLists.txt) | deps
	cmake -S . -B $(BUILD_DIR) $(CMAKE_FLAGS)
	@touch $@

build: deps $(BUILD_DIR)/.configured
	cmake --build $(BUILD_DIR) -j$(JOBS)

# --- FreeCAD user Mod folder -------------------------------------------------
# FreeCAD itself says where it reads user modules from: that honours
# FREECAD_USER_DATA, FREECAD_USER_HOME and XDG_DATA_HOME, which a path spelt
# out here would not (~/.FreeCAD/Mod is not read by 0.20). FreeCAD 0.20 silently
# ignores FREECAD_USER_DATA when that folder does not exist, hence the mkdir.
define find_mod_dir
if [ -n "$$FREECAD_USER_DATA" ]; then mkdir -p "$$FREECAD_USER_DATA"; fi; \
moddir=$$($(FREECADCMD) -c "import FreeCAD; print('DNURBS_MODDIR=' + FreeCAD.getUserAppDataDir() + 'Mod')" 2>/dev/null \
  | sed -n 's/^DNURBS_MODDIR=//p'); \
[ -n "$$moddir" ] || { echo "install: could not ask $(FREECADCMD) for its user Mod folder" >&2; exit 1; }; \
link="$$moddir/$(ADDON_NAME)"
endef

install: build
	@$(find_mod_dir); \
	if [ -L "$$link" ] && [ "$$(readlink -f "$$link")" = "$(REPO_DIR)" ]; then \
	  echo "install: $$link already links to $(REPO_DIR)"; \
	elif [ -e "$$link" ] && [ ! -L "$$link" ]; then \
	  echo "install: $$link exists and is not a link; remove it first" >&2; exit 1; \
	else \
	  mkdir -p "$$moddir" && ln -sfn "$(REPO_DIR)" "$$link" \
	    && echo "install: linked $$link -> $(REPO_DIR)"; \
	fi; \
	seen=$$($(FREECADCMD) -c "import os, FreeCAD, DNurbsWorkbench; \
print('DNURBS_PKG=' + os.path.realpath(os.path.dirname(DNurbsWorkbench.__file__))); \
print('DNURBS_INIT=' + str('tests.freecad_suite' in FreeCAD.__unit_test__))" 2>/dev/null); \
	pkg=$$(echo "$$seen" | sed -n 's/^DNURBS_PKG=//p'); \
	init=$$(echo "$$seen" | sed -n 's/^DNURBS_INIT=//p'); \
	if [ "$$pkg" != "$(REPO_DIR)/DNurbsWorkbench" ] || [ "$$init" != "True" ]; then \
	  echo "install: FreeCAD does not load this checkout (package: '$$pkg', Init.py ran: '$$init')" >&2; \
	  exit 1; \
	fi; \
	echo "install: FreeCAD loads DNurbsWorkbench from $$pkg"

uninstall:
	@$(find_mod_dir); \
	if [ -L "$$link" ]; then \
	  rm -f "$$link" && echo "uninstall: removed $$link"; \
	elif [ -e "$$link" ]; then \
	  echo "uninstall: $$link is not a link made by make install; left alone" >&2; exit 1; \
	else \
	  echo "uninstall: nothing installed at $$link"; \
	fi

# --- tests, demo, benchmarks -------------------------------------------------
test: install
	$(PYTHON) tests/run_all.py

test-one: install
	@[ -n "$(T)" ] || { echo "usage: make test-one T=tests/features/test_state.py" >&2; exit 1; }
	$(PYTHON) tests/run_all.py $(T)

# The demo builds headless (freecadcmd), then renders in the real GUI under Xvfb.
# freecadcmd hides a script's exceptions (exit 0): demo.py exits non-zero itself.
DEMO_OUT := $(REPO_DIR)/out
# The main job: round the sample bracket (DNurbsWorkbench/demo.py is the sculpt demo).
DEMO_SCRIPT := DNurbsWorkbench/gui/round_demo.py
XVFB_RUN := xvfb-run -a -s "-screen 0 1280x1024x24"

demo: install
	@mkdir -p "$(DEMO_OUT)"
	@DNURBS_DEMO_OUT="$(DEMO_OUT)" $(FREECADCMD) $(DEMO_SCRIPT) \
	  > "$(DEMO_OUT)/demo-build.log" 2>&1; rc=$$?; \
	grep '^demo:' "$(DEMO_OUT)/demo-build.log"; \
	[ $$rc -eq 0 ] || { tail -20 "$(DEMO_OUT)/demo-build.log" >&2; exit $$rc; }
	@DNURBS_DEMO_OUT="$(DEMO_OUT)" QTWEBENGINE_CHROMIUM_FLAGS=--no-sandbox \
	  $(XVFB_RUN) freecad $(DEMO_SCRIPT) > "$(DEMO_OUT)/demo-render.log" 2>&1; rc=$$?; \
	grep '^demo:' "$(DEMO_OUT)/demo-render.log"; \
	[ $$rc -eq 0 ] || { tail -20 "$(DEMO_OUT)/demo-render.log" >&2; exit $$rc; }
	@! grep -n Traceback "$(DEMO_OUT)"/demo-*.log || { echo "demo: Traceback in the logs above" >&2; exit 1; }

# Benchmarks run under the FreeCAD interpreter with this checkout importable;
# each prints one JSON document on stdout (progress goes to stderr).
BENCH_SCRIPTS := $(sort $(wildcard bench/*.py))

bench: build
	@[ -n "$(BENCH_SCRIPTS)" ] || echo "bench: no bench/*.py yet" >&2
	@set -e; for f in $(BENCH_SCRIPTS); do \
	  echo "bench: $$f" >&2; PYTHONPATH="$(REPO_DIR)" $(PYTHON) "$$f"; \
	done

clean:
	rm -rf $(BUILD_DIR) out
	rm -f DNurbsWorkbench/_dnurbs*.so
