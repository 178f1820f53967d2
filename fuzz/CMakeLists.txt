# libFuzzer targets, one per reader of untrusted bytes (docs/fuzzing.md). Configured only
# with -DPENUMBRA_FUZZ=ON and clang; the root CMakeLists.txt instruments the library.
set(PENUMBRA_FUZZ_TARGETS fuzz_gltf fuzz_glb fuzz_obj fuzz_json_scene fuzz_exr fuzz_png)
add_custom_target(fuzz)
foreach(target ${PENUMBRA_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE penumbra_lib)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(fuzz ${target})
endforeach()
