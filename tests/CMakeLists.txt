find_package(GTest REQUIRED)
# Every test file named (library/cmake_lists_test.cpp checks that none is left out).
set(PENUMBRA_TEST_SOURCES
  bsdf/bsdf_test.cpp
  cli/cli_errors_test.cpp
  cli/compare_cli_test.cpp
  cli/hostile_cli_test.cpp
  cli/isa_cli_test.cpp
  cli/temporal_cli_test.cpp
  denoise/denoise_test.cpp
  image/compare_io_test.cpp
  image/compare_test.cpp
  image/convolution_test.cpp
  image/flip_test.cpp
  image/metrics_test.cpp
  image/ssim_test.cpp
  library/cmake_lists_test.cpp
  library/folder_order_test.cpp
  lights/area_light_test.cpp
  lights/round_light_test.cpp
  lights/textured_light_test.cpp
  ltc/ltc_accuracy_test.cpp
  ltc/ltc_fit_test.cpp
  ltc/ltc_polygon_sampler_test.cpp
  ltc/ltc_table_test.cpp
  ltc/ltc_test.cpp
  ltc/polygon_integral_test.cpp
  math/blue_noise_test.cpp
  math/chi2_test.cpp
  math/sampler_test.cpp
  math/sampling_test.cpp
  math/screen_sampler_test.cpp
  render/analytic_simd_test.cpp
  render/analytic_test.cpp
  render/edge_antialias_test.cpp
  render/edge_pixels_test.cpp
  render/frame_test.cpp
  render/gbuffer_simd_test.cpp
  render/light_selection_test.cpp
  render/lighting_test.cpp
  render/ray_budget_test.cpp
  render/reference_test.cpp
  render/round_lights_test.cpp
  render/textured_lights_test.cpp
  render/sampling_simd_test.cpp
  render/shadow_ray_mis_test.cpp
  render/validation_test.cpp
  scene/gltf_buffer_test.cpp
  scene/gltf_features_test.cpp
  scene/loaders_test.cpp
  study/study_test.cpp
  temporal/camera_path_test.cpp
  temporal/filter_scale_test.cpp
  temporal/temporal_test.cpp
  util/parse_number_test.cpp
  util/path_test.cpp
  util/pixel_memory_test.cpp
  view/display_image_test.cpp
  view/light_edit_test.cpp
  view/view_camera_test.cpp
  view/view_cli_test.cpp
  view/view_renderer_test.cpp
  view/view_script_test.cpp
  view/view_state_test.cpp
)
add_executable(penumbra_tests ${PENUMBRA_TEST_SOURCES} support/test_support.cpp render/render_helpers.cpp
                              math/chi2.cpp)
target_link_libraries(penumbra_tests PRIVATE penumbra_lib GTest::gtest_main)
target_compile_definitions(penumbra_tests PRIVATE
  PENUMBRA_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PENUMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PENUMBRA_CLI="$<TARGET_FILE:penumbra>"
  PENUMBRA_HAVE_VIEWER=$<BOOL:${PENUMBRA_HAVE_VIEWER}>)
add_dependencies(penumbra_tests penumbra)
include(GoogleTest)
gtest_discover_tests(penumbra_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# The installed CMake package: examples/ built out of tree against it renders what the CLI does.
add_test(NAME Package.InstallBuildsTheExampleOutOfTree
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package_test -DCLI=$<TARGET_FILE:penumbra>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/package/install_and_build_example.cmake)
set_tests_properties(Package.InstallBuildsTheExampleOutOfTree PROPERTIES TIMEOUT 600)

# The Python package (docs/python.md): one CTest test per unittest class of
# tests/python/test_penumbra.py, run with the Python the module was built for.
if(PENUMBRA_HAVE_PYTHON)
  foreach(case MatchesCli CompareMatchesCli Errors Arrays Example)
    add_test(NAME Python.${case} COMMAND ${Python_EXECUTABLE} -m unittest -v test_penumbra.${case}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(Python.${case} PROPERTIES TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PENUMBRA_CLI=$<TARGET_FILE:penumbra>;PENUMBRA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
