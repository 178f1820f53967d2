# libFuzzer targets, one per reader of untrusted bytes (docs/fuzzing.md). Configured only
# with -DPENUMBRA_FUZZ=ON and clang; the root CMakeLists.txt instruments the library.
set(PENUMBRA_FUZZ_TARGETS fuzz_gltf fuzz_glb fuzz_obj fuzz_json_scene fuzz_exr fuzz_png)
find_path(PENUMBRA_STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)  # tinygltf includes <stb_image.h>
add_library(penumbra_fuzz_parsers OBJECT instrumented_parsers.cpp)
target_include_directories(penumbra_fuzz_parsers PRIVATE ${PENUMBRA_STB_INCLUDE_DIR})
target_link_libraries(penumbra_fuzz_parsers PRIVATE TinyGLTF::TinyGLTF tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json)
target_compile_options(penumbra_fuzz_parsers PRIVATE -w)  # third-party code
add_custom_target(fuzz)
foreach(target ${PENUMBRA_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp $<TARGET_OBJECTS:penumbra_fuzz_parsers>)
  target_link_libraries(${target} PRIVATE penumbra_lib)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(fuzz ${target})
endforeach()
