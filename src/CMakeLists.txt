# The command-line tool.
add_executable(qiso qiso/main.cpp)
target_link_libraries(qiso PRIVATE qiso_program_settings)
target_compile_definitions(qiso PRIVATE
  QISO_VERSION="${PROJECT_VERSION}"
  QISO_BUNDLED_MESH="${PROJECT_SOURCE_DIR}/examples/Quasiisothermic_layout/data/roof.off")
