# Quasiisothermic layout: curvature-aligned conformal quad layouts and S-isothermic
# (planar, touching-incircle) quad meshes of triangulated disks.
cmake_minimum_required(VERSION 3.16)
project(Quasiisothermic_layout VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(QISO_WITH_TBB "Parallelise with TBB when it is found" ON)
option(QISO_WITH_CHOLMOD "Use SuiteSparse CHOLMOD when it is found" ON)
option(QISO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(QISO_BUILD_EXAMPLES "Build the example programs" ON)
option(QISO_BUILD_BENCHMARK "Build the benchmark program" ON)

find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED)
include(CGAL_Eigen3_support)
if(NOT TARGET CGAL::Eigen3_support)
  message(FATAL_ERROR "Eigen 3 is required (Debian: libeigen3-dev).")
endif()

# The package is header-only: one interface target carries its include path and its
# required dependencies. The optional accelerations are targets of their own, as CGAL's
# CGAL::TBB_support: a program links those it wants, and nothing is defined for it
# otherwise.
add_library(Quasiisothermic_layout INTERFACE)
add_library(CGAL::Quasiisothermic_layout ALIAS Quasiisothermic_layout)
target_include_directories(Quasiisothermic_layout INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(Quasiisothermic_layout INTERFACE CGAL::CGAL CGAL::Eigen3_support)

# CHOLMOD's supernodal Cholesky for the package's sparse solves (defines CGAL_QISO_USE_CHOLMOD).
if(QISO_WITH_CHOLMOD)
  find_path(QISO_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(QISO_CHOLMOD_LIBRARY cholmod)
  if(QISO_CHOLMOD_INCLUDE_DIR AND QISO_CHOLMOD_LIBRARY)
    add_library(Quasiisothermic_layout_CHOLMOD_support INTERFACE)
    add_library(CGAL::Quasiisothermic_layout_CHOLMOD_support ALIAS Quasiisothermic_layout_CHOLMOD_support)
    target_include_directories(Quasiisothermic_layout_CHOLMOD_support INTERFACE ${QISO_CHOLMOD_INCLUDE_DIR})
    target_link_libraries(Quasiisothermic_layout_CHOLMOD_support INTERFACE ${QISO_CHOLMOD_LIBRARY})
    target_compile_definitions(Quasiisothermic_layout_CHOLMOD_support INTERFACE CGAL_QISO_USE_CHOLMOD)
    message(STATUS "Quasiisothermic_layout: CHOLMOD found (${QISO_CHOLMOD_LIBRARY})")
  endif()
endif()

if(QISO_WITH_TBB)
  find_package(TBB QUIET)
  include(CGAL_TBB_support)
endif()

# This project's own programs (qiso, the examples, the tests, the benchmark): the package
# with every acceleration that was found. CGAL checks the FPU rounding mode at run time in
# debug builds; valgrind does not emulate it, and the exact predicates do not depend on it.
add_library(qiso_program_settings INTERFACE)
target_link_libraries(qiso_program_settings INTERFACE Quasiisothermic_layout)
if(TARGET CGAL::TBB_support)
  target_link_libraries(qiso_program_settings INTERFACE CGAL::TBB_support)
  message(STATUS "Quasiisothermic_layout: TBB found, parallel curvature and assembly enabled")
endif()
if(TARGET Quasiisothermic_layout_CHOLMOD_support)
  target_link_libraries(qiso_program_settings INTERFACE Quasiisothermic_layout_CHOLMOD_support)
endif()
target_compile_definitions(qiso_program_settings INTERFACE CGAL_DISABLE_ROUNDING_MATH_CHECK)

if(QISO_BUILD_TESTS)
  enable_testing() # before the examples, which register themselves as tests
endif()
add_subdirectory(src)
if(QISO_BUILD_EXAMPLES)
  add_subdirectory(examples/Quasiisothermic_layout)
endif()
if(QISO_BUILD_TESTS OR QISO_BUILD_BENCHMARK)
  add_subdirectory(test/Quasiisothermic_layout)
endif()

# The manual: `cmake --build build --target doc` (needs doxygen; fails on any warning). Its
# formulas are typeset by Debian's MathJax (libjs-mathjax), linked into the output, so that
# the pages render without a network.
find_package(Doxygen QUIET)
find_path(QISO_MATHJAX_DIR MathJax.js PATHS /usr/share/javascript/mathjax /usr/share/mathjax NO_DEFAULT_PATH)
if(DOXYGEN_FOUND AND QISO_MATHJAX_DIR)
  set(QISO_DOC_OUTPUT ${CMAKE_BINARY_DIR}/doc)
  configure_file(doc/Quasiisothermic_layout/Doxyfile.in ${CMAKE_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(doc
    COMMAND ${CMAKE_COMMAND} -E make_directory ${QISO_DOC_OUTPUT}/html
    COMMAND ${CMAKE_COMMAND} -E create_symlink ${QISO_MATHJAX_DIR} ${QISO_DOC_OUTPUT}/html/mathjax
    COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_BINARY_DIR}/Doxyfile
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "Building the manual with Doxygen (warnings are errors)"
    VERBATIM)
elseif(DOXYGEN_FOUND)
  message(STATUS "Quasiisothermic_layout: no local MathJax (Debian: libjs-mathjax); the doc target is not available")
endif()
