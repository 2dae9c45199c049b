cmake_minimum_required(VERSION 3.25)
project(safeplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SAFEPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SAFEPLAN_TSAN "Build with ThreadSanitizer (the C-Forest planner threads)" OFF)
option(SAFEPLAN_WERROR "Treat warnings in the project's own code as errors" ON)
option(SAFEPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SAFEPLAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SAFEPLAN_FUZZ "Build the libFuzzer targets (clang; ASan + UBSan; tools/run-fuzz)" OFF)
option(SAFEPLAN_NATIVE "Optimise for the build machine's processor (-march=native, without AVX-512)" ON)

# Warnings apply to the project's own targets only (third-party headers are SYSTEM).
add_library(safeplan_warnings INTERFACE)
target_compile_options(safeplan_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${SAFEPLAN_WERROR}>:-Werror>)

# Applied to every target alike: Eigen's alignment depends on the instruction set, so mixing
# translation units built with and without it would break its ABI.
# AVX-512 stays off here: GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512
# packet code, and Eigen's alignment would change with it. The one loop that gains from it
# (planner/collision/lanes/sphere_lanes_avx512.cpp, no Eigen) is built for AVX-512 on its own and
# chosen at run time.
if(SAFEPLAN_NATIVE)
  add_compile_options(-march=native -mno-avx512f)
endif()

if(SAFEPLAN_SANITIZE AND SAFEPLAN_TSAN)
  message(FATAL_ERROR "SAFEPLAN_SANITIZE and SAFEPLAN_TSAN cannot be combined (ASan and TSan exclude each other)")
endif()
if(SAFEPLAN_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(SAFEPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SAFEPLAN_FUZZ needs clang (libFuzzer): configure with CXX=clang++ (tools/run-fuzz does)")
  endif()
  # Every library is instrumented for coverage and checked by ASan + UBSan; only the fuzz
  # targets link libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SAFEPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ompl REQUIRED)
find_package(Threads REQUIRED)
# Convex hulls of collision meshes (issue 12): the reentrant library, linked statically (no
# start-up cost for the plan processes that never read a mesh).
find_package(Qhull CONFIG REQUIRED)
# The physics harness (sim/): Bullet through CMake's FindBullet module (float build), OSMesa
# and GLU through pkg-config, libpng. See shared notes: never link OpenGL::GL before OSMesa.
find_package(Bullet REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(GLU REQUIRED IMPORTED_TARGET glu)
find_package(PNG REQUIRED)
# Batch results (batch/): Debian's libsqlite3.
find_package(SQLite3 REQUIRED)

add_subdirectory(planner)
add_subdirectory(humans)
add_subdirectory(sim)
add_subdirectory(batch)
add_subdirectory(tools)

if(SAFEPLAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SAFEPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(SAFEPLAN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
