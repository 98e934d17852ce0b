# libFuzzer targets, one per reader (configured with BEYOND_FUZZ=ON and clang, see `make fuzz`):
# tests/fuzz/<name>.cpp -> fuzz_<name>, its seed corpus in tests/fuzz/corpus/<name>/ (made by
# make_corpus.py from the tests' fixtures; inputs of crashes found are added there). Every module
# is compiled with -fsanitize=fuzzer-no-link (coverage) and these link libFuzzer's main.
# ctest runs each target once over its corpus (-runs=0, 30 s per input at most): the regression
# test of what was found.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/targets.txt fuzz_targets)  # also read by the Makefile
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/targets.txt)
set(fuzz_libs_habitat_json beyond::task)
set(fuzz_libs_habitat_json_gz beyond::task)
set(fuzz_libs_sidecar beyond::scene)
set(fuzz_libs_ply beyond::scene)
set(fuzz_libs_glb_roundtrip beyond::scene)
set(fuzz_libs_preset beyond::eval)
set(fuzz_libs_episode_spec beyond::episodes)
set(fuzz_libs_results beyond::report)
set(fuzz_libs_thresholds beyond::report)
set(fuzz_libs_model_card beyond::learn)
set(fuzz_libs_name_patterns beyond::scene)
set(fuzz_libs_hm3d_semantic_txt beyond::scene)
set(fuzz_libs_mp3d_house beyond::scene)
set(fuzz_libs_furniture_catalog beyond::scene)
set(fuzz_private_ply ${CMAKE_SOURCE_DIR}/lib/scene/src)
set(fuzz_private_hm3d_semantic_txt ${CMAKE_SOURCE_DIR}/lib/scene/src)
set(fuzz_private_mp3d_house ${CMAKE_SOURCE_DIR}/lib/scene/src)
if(NOT BEYOND_LEARN)
  list(REMOVE_ITEM fuzz_targets model_card)  # the model-card reader is lib/learn's
endif()
foreach(name ${fuzz_targets})
  add_executable(fuzz_${name} ${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE ${BEYOND_WARNINGS})
  target_compile_definitions(fuzz_${name} PRIVATE BEYOND_FIXTURES="${CMAKE_SOURCE_DIR}/tests/fixtures")
  target_include_directories(fuzz_${name} PRIVATE ${fuzz_private_${name}})
  target_link_libraries(fuzz_${name} PRIVATE ${fuzz_libs_${name}})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  if(BEYOND_BUILD_TESTS)
    add_test(NAME fuzz_corpus_${name}
             COMMAND fuzz_${name} -runs=0 -timeout=30 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS fuzz)
  endif()
endforeach()
