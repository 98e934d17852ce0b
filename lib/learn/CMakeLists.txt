# The learn module: libtorch networks and their trainers. The only module that includes torch
# headers (in its .cpp files only: its public headers are torch-free). Its modules register
# themselves (WHOLE_ARCHIVE) and its presets (lib/learn/presets/*.json) are added to the
# built-in ones. Not part of the installed C++ package (it would pull libtorch into consumers).
find_package(Torch REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(OpenMP REQUIRED)
file(GLOB learn_preset_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/presets/*.json)
set(learn_preset_source ${CMAKE_CURRENT_BINARY_DIR}/learn_presets.cpp)
add_custom_command(
  OUTPUT ${learn_preset_source}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/presets -DOUT=${learn_preset_source}
          -DFUNC=learn_preset_sources -P ${CMAKE_SOURCE_DIR}/lib/agents/embed_presets.cmake
  DEPENDS ${learn_preset_files} ${CMAKE_SOURCE_DIR}/lib/agents/embed_presets.cmake
  COMMENT "Embedding the learned pipelines' presets")
beyond_module(learn DEPS beyond::eval beyond::report WHOLE_ARCHIVE NO_INSTALL)
target_sources(beyond_learn PRIVATE ${learn_preset_source})
target_link_libraries(beyond_learn PRIVATE ${TORCH_LIBRARIES} OpenSSL::Crypto OpenMP::OpenMP_CXX)
target_compile_definitions(beyond_learn PRIVATE BEYOND_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
