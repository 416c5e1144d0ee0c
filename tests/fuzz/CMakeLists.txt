# libFuzzer targets (COVARIANT_FUZZ=ON, clang): built and run by scripts/fuzz.
foreach(target scene_loader_fuzzer gltf_loader_fuzzer obj_reader_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE COVARIANT_CORPUS_DIR="${PROJECT_SOURCE_DIR}/tests/corpus")
endforeach()
target_link_libraries(scene_loader_fuzzer PRIVATE covariant_scenes)
target_link_libraries(gltf_loader_fuzzer PRIVATE covariant_scenes)
target_link_libraries(obj_reader_fuzzer PRIVATE covariant_scenes)  # fuzz_checks.h
