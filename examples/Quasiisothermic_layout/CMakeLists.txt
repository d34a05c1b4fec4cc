# Example programs, one per stage of the pipeline. Each runs on a bundled mesh.

# qiso_add_example(NAME): builds NAME.cpp and runs it as a test on its default input.
function(qiso_add_example name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE qiso_program_settings)
  target_compile_definitions(${name} PRIVATE QISO_EXAMPLE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(QISO_BUILD_TESTS)
    add_test(NAME example_${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endfunction()
qiso_add_example(parameterize_with_cones)
qiso_add_example(optimize_s_isothermic)
qiso_add_example(estimate_curvature)
qiso_add_example(remesh)
qiso_add_example(seamless_layout_with_automatic_cones)
qiso_add_example(quasiisothermic_pipeline)
qiso_add_example(surface_with_holes)
qiso_add_example(closed_surface)
