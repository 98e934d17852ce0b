cmake_minimum_required(VERSION 3.24)
project(beyond VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BEYOND_WERROR "Treat warnings as errors" ON)
option(BEYOND_BUILD_TESTS "Build the GoogleTest suites" ON)
option(BEYOND_BUILD_BENCH "Build the benchmarks" ON)
# lib/learn (libtorch): the learned pipelines and `beyond train`. OFF leaves them out, with the
# suites that need them (test_learn, the end-to-end test_cli, ci_gate, fuzz_model_card); the TSan
# build (`make tsan`) uses it, as the suites it runs (eval, episodes, report) never reach lib/learn.
option(BEYOND_LEARN "Build lib/learn: the learned pipelines and beyond train" ON)
# Unity build: each target's sources compiled in batches of 8 per translation unit, so the heavy
# headers (Eigen, nlohmann-json, CGAL, libtorch, GoogleTest) are parsed once per batch rather than
# once per file. A clean build, which CI pays three times over (GCC, ASan, TSan), takes about half
# the time. Names at namespace scope of a source file (anonymous namespaces included) must
# therefore be unique within its target. OFF builds file by file (quicker for one edited file).
option(BEYOND_UNITY "Unity build of every module, test and benchmark target" ON)
if(BEYOND_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

# Release builds at -O2, not CMake's -O3: the benchmarks run as fast (bench/, GCC 12 vectorises at
# -O2 too) and a clean build takes less time, which CI pays three times over (issue 18). The test
# programs themselves are built at -O1 (tests/CMakeLists.txt): the code they test is the libraries'.
# (Compile options come after CMAKE_CXX_FLAGS_RELEASE on the command line, so the last -O wins.)
add_compile_options($<$<CONFIG:Release>:-O2>)

# Byte-identical output on every machine: no fused multiply-add contraction (GCC contracts by
# default where the target has FMA, which changes float results).
add_compile_options(-ffp-contract=off)

# Sanitized and fuzzing builds (`make sanitize`, `make tsan`, `make fuzz`; see the Makefile): every
# target of the tree, tests included, is compiled and linked with the sanitizers named here, and
# any finding aborts (-fno-sanitize-recover), so a sanitizer report fails its test.
set(BEYOND_SANITIZE "" CACHE STRING "Sanitizers for every target: address,undefined or thread")
option(BEYOND_FUZZ "Instrument every module for libFuzzer and build tests/fuzz (clang)" OFF)
if(BEYOND_SANITIZE)
  add_compile_options(-fsanitize=${BEYOND_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${BEYOND_SANITIZE})
  # Our own assert()s stay on (no NDEBUG) but CGAL's internal checks stay off, as in the Release
  # build: Surface_mesh_shortest_path asserts !node->is_null_face() for sources at border
  # vertices, a check CGAL's own release code does not need (CGAL issue #8499); the geodesic
  # results are checked against an independent solver in tests/nav instead. See beyond_cgal().
  set(BEYOND_CGAL_DEFINITIONS CGAL_NDEBUG)
endif()
if(BEYOND_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BEYOND_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Warnings apply to our own targets only (see beyond_module below).
set(BEYOND_WARNINGS -Wall -Wextra -Wpedantic -Wnon-virtual-dtor)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND BEYOND_WARNINGS -Wshadow=local)
else()
  list(APPEND BEYOND_WARNINGS -Wshadow-uncaptured-local)
endif()
if(BEYOND_WERROR)
  list(APPEND BEYOND_WARNINGS -Werror)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# beyond_module(<name> DEPS <targets...> [WHOLE_ARCHIVE]): a static library from
# lib/<name>/src/*.cpp with public headers under lib/<name>/include/beyond/<name>/.
# WHOLE_ARCHIVE: whoever links beyond::<name> gets every object file of it, so modules that
# register themselves from static initialisers (lib/agents/registry.hpp) are never dropped.
# NO_INSTALL: not part of the installed C++ package.
function(beyond_module name)
  cmake_parse_arguments(M "WHOLE_ARCHIVE;NO_INSTALL" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(NOT srcs)
    message(STATUS "module ${name}: no sources yet, skipped")
    return()
  endif()
  add_library(beyond_${name} STATIC ${srcs})
  if(M_WHOLE_ARCHIVE)
    add_library(beyond_${name}_whole INTERFACE)
    target_link_libraries(
      beyond_${name}_whole INTERFACE
      "$<BUILD_INTERFACE:$<LINK_LIBRARY:WHOLE_ARCHIVE,beyond_${name}>>"
      "$<INSTALL_INTERFACE:$<LINK_LIBRARY:WHOLE_ARCHIVE,beyond::${name}_objects>>")
    add_library(beyond::${name} ALIAS beyond_${name}_whole)
    # Installed: beyond::<name> is the whole-archive link, beyond::<name>_objects the archive.
    set_target_properties(beyond_${name}_whole PROPERTIES EXPORT_NAME ${name})
    set_target_properties(beyond_${name} PROPERTIES EXPORT_NAME ${name}_objects)
    if(NOT M_NO_INSTALL)
      install(TARGETS beyond_${name}_whole EXPORT beyondTargets)
    endif()
  else()
    add_library(beyond::${name} ALIAS beyond_${name})
    set_target_properties(beyond_${name} PROPERTIES EXPORT_NAME ${name})
  endif()
  target_include_directories(beyond_${name} PUBLIC
                             $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(beyond_${name} PRIVATE ${BEYOND_WARNINGS})
  target_link_libraries(beyond_${name} PUBLIC ${M_DEPS})
  if(M_NO_INSTALL)
    return()
  endif()
  install(TARGETS beyond_${name} EXPORT beyondTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# beyond_cgal(<target>): links CGAL, with the build's CGAL definitions (see BEYOND_SANITIZE).
function(beyond_cgal target)
  target_link_libraries(${target} PUBLIC CGAL::CGAL)
  target_compile_definitions(${target} PRIVATE ${BEYOND_CGAL_DEFINITIONS})
endfunction()

add_subdirectory(lib)
add_subdirectory(cli)

# The C++ package: `make install PREFIX=...` installs the headers, the static libraries and
# lib/cmake/beyond, so that find_package(beyond) + target_link_libraries(x beyond::eval) works
# (examples/custom_agent is such a consumer).
install(EXPORT beyondTargets NAMESPACE beyond:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/beyond)
configure_package_config_file(cmake/beyondConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/beyondConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/beyond)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/beyondConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/beyondConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/beyondConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/beyond)

if(BEYOND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BEYOND_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(BEYOND_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
