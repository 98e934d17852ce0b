# The agents module: the Agent interface, the role modules and their registry, the presets.
# The built-in presets are lib/agents/presets/*.json, compiled in by embed_presets.cmake.
file(GLOB preset_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/presets/*.json)
set(preset_source ${CMAKE_CURRENT_BINARY_DIR}/builtin_presets.cpp)
add_custom_command(
  OUTPUT ${preset_source}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/presets -DOUT=${preset_source}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_presets.cmake
  DEPENDS ${preset_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_presets.cmake
  COMMENT "Embedding the built-in pipeline presets")
# Modules register themselves from static initialisers: link the library whole, or the linker
# drops the object files nothing refers to by name (and their registrations with them).
beyond_module(agents DEPS beyond::task beyond::render beyond::mapping WHOLE_ARCHIVE)
target_sources(beyond_agents PRIVATE ${preset_source})
