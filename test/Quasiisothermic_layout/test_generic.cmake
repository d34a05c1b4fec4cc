# The genericity test: the whole pipeline on Surface_mesh (two kernels, a user-supplied
# vertex point map), Polyhedron_3 and, when it is found, OpenMesh; and the library's entry
# point against qiso on the bundled meshes and, where the shared data set is beside the
# project, on its real shells (and test_s_isothermic's domes on its hemisphere).
qiso_add_test(test_generic test_generic.cpp)
get_filename_component(QISO_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
if(IS_DIRECTORY "${QISO_SHARED_DATA_DIR}")
  target_compile_definitions(test_generic PRIVATE QISO_SHARED_DATA_DIR="${QISO_SHARED_DATA_DIR}")
  target_compile_definitions(test_s_isothermic PRIVATE QISO_SHARED_DATA_DIR="${QISO_SHARED_DATA_DIR}")
  message(STATUS "test_generic, test_s_isothermic: the shared meshes of ${QISO_SHARED_DATA_DIR} are used too")
endif()

# OpenMesh by its header and its core library. (Debian 12's OpenMeshConfig.cmake points
# at a wrong prefix, so neither config mode nor CGAL's FindOpenMesh find it there.) The
# OpenMesh case is compiled only when the library is there; the other cases always are.
find_path(QISO_OPENMESH_INCLUDE_DIR OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh)
find_library(QISO_OPENMESH_LIBRARY OpenMeshCore)
if(QISO_OPENMESH_INCLUDE_DIR AND QISO_OPENMESH_LIBRARY)
  target_include_directories(test_generic PRIVATE ${QISO_OPENMESH_INCLUDE_DIR})
  target_link_libraries(test_generic PRIVATE ${QISO_OPENMESH_LIBRARY})
  target_compile_definitions(test_generic PRIVATE QISO_TEST_WITH_OPENMESH _USE_MATH_DEFINES NOMINMAX)
  message(STATUS "test_generic: OpenMesh found (${QISO_OPENMESH_LIBRARY}), the pipeline is also tested on OpenMesh")
else()
  message(STATUS "test_generic: OpenMesh not found (Debian: libopenmesh-dev); the OpenMesh case of test_generic "
                 "is not built")
endif()

# The README's library snippet, its first C++ block, compiled as written into a test of
# test_generic (Generic.ReadmeLibrarySnippet); cmake runs again when the README changes.
set(QISO_README "${PROJECT_SOURCE_DIR}/README.md")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${QISO_README}")
file(READ "${QISO_README}" QISO_README_TEXT)
string(REGEX MATCH "```c\\+\\+\n([^`]*)```" QISO_README_SNIPPET "${QISO_README_TEXT}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "README.md has no ```c++ block: the library snippet the tests compile")
endif()
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/readme_library_snippet.inc.new" "${CMAKE_MATCH_1}")
configure_file("${CMAKE_CURRENT_BINARY_DIR}/readme_library_snippet.inc.new"
               "${CMAKE_CURRENT_BINARY_DIR}/readme_library_snippet.inc" COPYONLY) # touched only when it changed
target_include_directories(test_generic PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
