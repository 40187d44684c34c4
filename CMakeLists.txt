# SPDX-License-Identifier: GPL-3.0-or-later
#
# DNurbs top-level build. The compiled solver lives in solver_cpp/ (its own
# CMakeLists.txt builds the pybind11 module _dnurbs into DNurbsWorkbench/ and
# the GoogleTest executable registered with ctest). Configure against the
# interpreter FreeCAD embeds:
#   cmake -S . -B build -DPython3_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=Release
cmake_minimum_required(VERSION 3.18)
project(DNurbs LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# FreeCAD 0.20.2 on Debian 12 embeds /usr/bin/python3; a different python3
# first on PATH would produce a module FreeCAD cannot load.
if(NOT Python3_EXECUTABLE)
  message(WARNING "Python3_EXECUTABLE not set: pass -DPython3_EXECUTABLE=/usr/bin/python3 "
                  "(the interpreter FreeCAD embeds), or use 'make build'.")
endif()

enable_testing()

# The solver core is developed on its own branch: a tree without it still
# configures and builds (nothing to compile), so the Python side can be tested.
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/solver_cpp/CMakeLists.txt")
  add_subdirectory(solver_cpp)
else()
  message(STATUS "DNurbs: solver_cpp/CMakeLists.txt not found, no compiled solver in this tree")
endif()
