cmake_minimum_required(VERSION 3.25)
project(reachdb VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# On by default: the build runs where it is built, and -march=native (AVX-512
# and FMA where present) makes the chain 2-5x faster (docs/network.md, "Build
# flags"). OFF for binaries that must run on other x86-64 machines.
option(REACHDB_NATIVE "Optimise for the host's instruction set (-march=native)" ON)
option(REACHDB_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(REACHDB_WERROR "Treat warnings as errors" ON)
option(REACHDB_FUZZ "Build libFuzzer targets (needs clang)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports std::string appends at -O3 as overlapping memcpy (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()
if(REACHDB_WERROR)
  add_compile_options(-Werror)
endif()
if(REACHDB_NATIVE)
  add_compile_options(-march=native)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 with AVX-512 flags Eigen's packet code (_mm512 extract/unpack in its
    # GEMM and reductions) as maybe-uninitialized / out of bounds: false positives.
    add_compile_options(-Wno-maybe-uninitialized -Wno-array-bounds)
  endif()
endif()
if(REACHDB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # With -fsanitize=address GCC 12-14 flag std::regex (in Catch2) as maybe uninitialized (GCC bug 105616).
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(Catch2 2.13 REQUIRED)

add_compile_definitions(REACHDB_VERSION="${PROJECT_VERSION}")

# Before any find_package of the libraries: CGAL's config declares
# BUILD_TESTING with a default of OFF, which would silently drop the tests.
include(CTest)

add_subdirectory(core)
add_subdirectory(core/generate)
add_subdirectory(core/blend)
add_subdirectory(exporters)
add_subdirectory(db)
add_subdirectory(cli)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
