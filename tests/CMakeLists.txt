find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per module folder: tests/<module>/*.cpp -> test_<module>, linked against
# that module only (its own dependencies come with it), so a test that reaches past the layering
# does not link. The fixtures a suite builds with another module are listed in BEYOND_TEST_FIXTURE_DEPS.
set(BEYOND_FIXTURES ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
set(BEYOND_TEST_FIXTURE_DEPS_eval episodes)    # episode sets generated for the runs under test
set(BEYOND_TEST_FIXTURE_DEPS_cli core)         # the binary is what cli tests run
set(BEYOND_TEST_FIXTURE_DEPS_learn episodes)   # episode sets the trainer rolls
set(test_modules core scene nav render task episodes mapping agents learn eval report cli)
if(NOT BEYOND_LEARN)
  # The end-to-end suites drive the whole binary, learned pipelines and beyond train included.
  list(REMOVE_ITEM test_modules learn cli)
endif()
foreach(module ${test_modules})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(srcs)
    add_executable(test_${module} ${srcs})
    if(module STREQUAL "cli")
      # File by file (see BEYOND_UNITY): each of these sources has its own run(), work(), scene().
      set_target_properties(test_${module} PROPERTIES UNITY_BUILD OFF)
    endif()
    target_compile_options(test_${module} PRIVATE ${BEYOND_WARNINGS} $<$<CONFIG:Release>:-O1>)
    target_compile_definitions(test_${module} PRIVATE
      BEYOND_FIXTURES="${BEYOND_FIXTURES}" BEYOND_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      BEYOND_BIN="$<TARGET_FILE:beyond>")
    if(TARGET beyond_${module})
      target_link_libraries(test_${module} PRIVATE beyond::${module})
    endif()
    foreach(dep ${BEYOND_TEST_FIXTURE_DEPS_${module}})
      target_link_libraries(test_${module} PRIVATE beyond::${dep})
    endforeach()
    target_link_libraries(test_${module} PRIVATE GTest::gtest GTest::gtest_main)
    add_dependencies(test_${module} beyond)
    # The end-to-end tests (label cli) are the longest: a COST makes ctest start them first on a
    # tree with no timing record of its own (a clean clone), so that no long test runs alone last.
    set(cost 0)
    if(module STREQUAL "cli")
      set(cost 50)
    endif()
    gtest_discover_tests(test_${module} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${module} COST ${cost})
  endif()
endforeach()

# The CI regression gate: the pipelines of .ci/gate_pipelines on a small fixed episode set of the
# demo scenes, checked against the committed thresholds .ci/thresholds.json by
# `beyond report --thresholds` (exit 1 on a violated threshold fails the test).
if(BEYOND_LEARN)  # the gate runs the learned pipelines too (.ci/gate_pipelines)
  add_test(NAME ci_gate COMMAND bash ${CMAKE_SOURCE_DIR}/.ci/gate.sh $<TARGET_FILE:beyond>
                                ${CMAKE_BINARY_DIR}/ci_gate)
  # COST: ctest starts the longest tests first (a clean clone has no timing record of its own).
  set_tests_properties(ci_gate PROPERTIES TIMEOUT 1200 COST 200)
endif()

# The C++ package: install into a fresh prefix, build examples/custom_agent against it with
# find_package(beyond), evaluate its own registered agent (.ci/package_test.sh).
add_test(NAME package_consumer COMMAND bash ${CMAKE_SOURCE_DIR}/.ci/package_test.sh
                                       ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/package_test)
set_tests_properties(package_consumer PROPERTIES TIMEOUT 900 COST 30)
