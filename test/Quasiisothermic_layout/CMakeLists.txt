# Tests, the reference-surface generator and the benchmark.
#
# Tests are grouped into a few executables, one per pipeline stage, because every
# translation unit that includes CGAL takes long to compile.

set(QISO_TEST_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_executable(qiso_reference_mesh make_reference_mesh.cpp)
target_include_directories(qiso_reference_mesh PRIVATE ${QISO_TEST_INCLUDE})
target_link_libraries(qiso_reference_mesh PRIVATE qiso_program_settings)

if(QISO_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)

  # qiso_add_test(NAME source...): one GoogleTest executable, registered with CTest.
  function(qiso_add_test name)
    add_executable(${name} ${ARGN})
    target_include_directories(${name} PRIVATE ${QISO_TEST_INCLUDE})
    target_link_libraries(${name} PRIVATE qiso_program_settings GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
      QISO_EXECUTABLE="$<TARGET_FILE:qiso>"
      QISO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(${name} qiso)
    # OpenBLAS's spinning threads slow the small factorizations of the tests badly when
    # ctest runs two tests at once.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 1800 ENVIRONMENT OPENBLAS_NUM_THREADS=1)
  endfunction()

  qiso_add_test(test_reference_surfaces test_reference_surfaces.cpp)
  qiso_add_test(test_curvature test_curvature.cpp)
  qiso_add_test(test_cli test_cli.cpp)
  qiso_add_test(test_cones test_cones.cpp)
  qiso_add_test(test_conformal test_conformal.cpp)
  qiso_add_test(test_remesh test_remesh.cpp)
  qiso_add_test(test_s_isothermic test_s_isothermic.cpp)
  qiso_add_test(test_topology test_topology.cpp)
  include(test_generic.cmake)
  qiso_add_test(test_report test_report.cpp)
endif()

if(QISO_BUILD_BENCHMARK)
  # The whole-process yardstick: CGAL's parameterizers as a CGAL user runs them.
  add_executable(qiso_cgal_parameterization benchmark/cgal_parameterization.cpp)
  target_link_libraries(qiso_cgal_parameterization PRIVATE CGAL::CGAL CGAL::Eigen3_support)
  # The benchmark program; it prints its table, it asserts nothing.
  add_executable(qiso_benchmark benchmark/qiso_benchmark.cpp)
  target_include_directories(qiso_benchmark PRIVATE ${QISO_TEST_INCLUDE} ${PROJECT_SOURCE_DIR}/src/qiso)
  target_link_libraries(qiso_benchmark PRIVATE qiso_program_settings)
  target_compile_definitions(qiso_benchmark PRIVATE QISO_EXECUTABLE="$<TARGET_FILE:qiso>"
    QISO_CGAL_PARAMETERIZATION="$<TARGET_FILE:qiso_cgal_parameterization>"
    QISO_REFERENCE_MESH="$<TARGET_FILE:qiso_reference_mesh>")
  add_dependencies(qiso_benchmark qiso qiso_cgal_parameterization qiso_reference_mesh)
endif()
