# One target per module; dependencies point one way (see ARCHITECTURE.md):
# core <- scene <- nav/render <- task <- episodes, mapping <- agents <- eval <- report <- learn
foreach(module core scene nav render task episodes mapping agents eval report learn)
  if(module STREQUAL "learn" AND NOT BEYOND_LEARN)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
