file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT BEYOND_LEARN)
  list(REMOVE_ITEM cli_srcs ${CMAKE_CURRENT_SOURCE_DIR}/cmd_train.cpp)  # beyond train is lib/learn's
endif()
add_executable(beyond ${cli_srcs})
target_compile_options(beyond PRIVATE ${BEYOND_WARNINGS})
# File by file: every command's source has its own Options and run() (see BEYOND_UNITY).
set_target_properties(beyond PROPERTIES UNITY_BUILD OFF)
target_compile_definitions(beyond PRIVATE BEYOND_VERSION="${PROJECT_VERSION}")
# The git revision, rewritten at every build (only when it changed, so nothing rebuilds).
set(revision_header ${CMAKE_CURRENT_BINARY_DIR}/generated/beyond_revision.hpp)
add_custom_target(beyond_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${revision_header}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_revision.cmake
  BYPRODUCTS ${revision_header}
  COMMENT "Recording the git revision")
add_dependencies(beyond beyond_revision)
target_include_directories(beyond PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Link every module that exists.
foreach(module core scene nav render task episodes mapping agents eval report learn)
  if(TARGET beyond_${module})
    target_link_libraries(beyond PRIVATE beyond::${module})
  endif()
endforeach()
target_link_libraries(beyond PRIVATE CLI11::CLI11)
set_target_properties(beyond PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS beyond RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
