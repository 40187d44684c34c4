# SPDX-License-Identifier: GPL-3.0-or-later
# The D-NURBS C++ core: static library, pybind11 module `_dnurbs` (built into
# DNurbsWorkbench/) and GoogleTest unit tests.
cmake_minimum_required(VERSION 3.18)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pybind11; print(pybind11.get_cmake_dir())"
                OUTPUT_VARIABLE DNURBS_PYBIND11_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
find_package(pybind11 CONFIG REQUIRED HINTS ${DNURBS_PYBIND11_DIR})

option(DNURBS_NATIVE "Optimize for the build machine's CPU" ON)

add_library(dnurbs_core STATIC
    src/basis.cpp src/quadrature.cpp src/derivs.cpp src/model.cpp src/surface_jacobian.cpp src/material.cpp
    src/element.cpp src/element_matrices.cpp src/physics.cpp src/assembled_operator.cpp src/kronecker.cpp
    src/springs.cpp src/constraints.cpp src/reduce.cpp src/energy.cpp src/simulation.cpp
    src/spatial.cpp src/analytic_surface.cpp src/ball_contact.cpp src/corner_ball.cpp
    src/surface_projection.cpp src/boundary_errors.cpp
    src/bspline_surface.cpp src/foot_point.cpp src/seam_check.cpp src/contact_surface.cpp)
target_include_directories(dnurbs_core PUBLIC include)
target_link_libraries(dnurbs_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# Parallelism is ours (over elements); Eigen must not nest its own in small GEMMs.
target_compile_definitions(dnurbs_core PUBLIC EIGEN_DONT_PARALLELIZE)
set_target_properties(dnurbs_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(dnurbs_core PRIVATE -Wall -Wextra -Wno-maybe-uninitialized)
if(DNURBS_NATIVE)
    # Wide vectors where the CPU has them (GCC defaults to 256 bits with AVX-512).
    target_compile_options(dnurbs_core PUBLIC -march=native -mprefer-vector-width=512)
endif()

# Trimming (§7.2) uses CGAL's exact predicates: its own object library keeps CGAL's
# headers and flags (-frounding-math) away from the rest of the core.
find_package(CGAL 5.5 REQUIRED)
add_library(dnurbs_trimming OBJECT src/trimming.cpp)
target_include_directories(dnurbs_trimming PUBLIC include)
target_link_libraries(dnurbs_trimming PRIVATE CGAL::CGAL Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_definitions(dnurbs_trimming PRIVATE EIGEN_DONT_PARALLELIZE)
set_target_properties(dnurbs_trimming PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(dnurbs_trimming PRIVATE -Wall -Wextra -Wno-maybe-uninitialized)
if(DNURBS_NATIVE)
    target_compile_options(dnurbs_trimming PRIVATE -march=native)
endif()
target_sources(dnurbs_core PRIVATE $<TARGET_OBJECTS:dnurbs_trimming>)
target_link_libraries(dnurbs_core PRIVATE $<LINK_ONLY:CGAL::CGAL>)

pybind11_add_module(_dnurbs bindings/module.cpp bindings/spatial.cpp bindings/trimming.cpp bindings/contact.cpp
    bindings/boundary_errors.cpp bindings/seam_check.cpp)
target_link_libraries(_dnurbs PRIVATE dnurbs_core)
set_target_properties(_dnurbs PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_SOURCE_DIR}/DNurbsWorkbench)

find_package(GTest)
if(GTest_FOUND)
    file(GLOB DNURBS_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
    if(DNURBS_TEST_SOURCES)
        add_executable(dnurbs_cpp_tests ${DNURBS_TEST_SOURCES})
        target_link_libraries(dnurbs_cpp_tests PRIVATE dnurbs_core GTest::gtest GTest::gtest_main)
        include(GoogleTest)
        gtest_discover_tests(dnurbs_cpp_tests)
    endif()
else()
    message(WARNING "GoogleTest not found (apt-get install libgtest-dev): C++ unit tests are not built")
endif()
