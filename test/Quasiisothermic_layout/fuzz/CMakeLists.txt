# libFuzzer target for qiso's input side: a standalone project, built with clang.
#
#   cmake -S test/Quasiisothermic_layout/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
#   cmake --build build-fuzz -j2
#   python3 test/Quasiisothermic_layout/fuzz/make_seed_corpus.py build-fuzz/seeds
#   build-fuzz/qiso_fuzz_input -max_total_time=240 -max_len=65536 build-fuzz/corpus build-fuzz/seeds
#
# Debian 12: clang and libclang-rt-14-dev. .ci/fuzz runs it for a fixed time.
cmake_minimum_required(VERSION 3.16)
project(Quasiisothermic_layout_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "The fuzzer needs clang (-DCMAKE_CXX_COMPILER=clang++).")
endif()

option(QISO_FUZZ_STAGES "Run the pipeline stages of this build of qiso on accepted inputs" ON)
set(QISO_FUZZ_LAST_STAGE "curvature" CACHE STRING "Last stage run on accepted inputs (curvature, layout, remesh, optimize)")
set(QISO_FUZZ_MAX_STAGE_VERTICES 2000 CACHE STRING "Larger accepted meshes skip the stages")
set(stages curvature layout remesh optimize)
list(FIND stages "${QISO_FUZZ_LAST_STAGE}" last_stage_index)
if(last_stage_index LESS 0)
  message(FATAL_ERROR "QISO_FUZZ_LAST_STAGE must be one of ${stages}")
endif()

set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED)
include(CGAL_Eigen3_support)

get_filename_component(QISO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
add_executable(qiso_fuzz_input fuzz_input.cpp)
target_include_directories(qiso_fuzz_input PRIVATE ${QISO_ROOT}/include)
target_link_libraries(qiso_fuzz_input PRIVATE CGAL::CGAL CGAL::Eigen3_support)
target_compile_definitions(qiso_fuzz_input PRIVATE
  CGAL_DISABLE_ROUNDING_MATH_CHECK
  QISO_FUZZ_STAGES=$<BOOL:${QISO_FUZZ_STAGES}>
  QISO_FUZZ_LAST_STAGE=${last_stage_index}
  QISO_FUZZ_MAX_STAGE_VERTICES=${QISO_FUZZ_MAX_STAGE_VERTICES})
set(sanitizers -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_compile_options(qiso_fuzz_input PRIVATE ${sanitizers} -g -O1 -fno-omit-frame-pointer)
target_link_options(qiso_fuzz_input PRIVATE ${sanitizers})
