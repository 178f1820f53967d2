cmake_minimum_required(VERSION 3.25)
project(penumbra VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PENUMBRA_NATIVE "Compile for this machine's CPU (-march=native)" OFF)
option(PENUMBRA_BUILD_TESTS "Build the test suite" ON)
option(PENUMBRA_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; docs/fuzzing.md)" OFF)
option(PENUMBRA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (docs/sanitizers.md)" OFF)

find_package(embree 3.13 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)  # Debian's libstb-dev (image decoding for OBJ textures)
find_package(hwy 1.0 REQUIRED)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)  # Debian's libhwy-dev: SIMD kernels with runtime dispatch (util/simd_isa.h)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(PENUMBRA_NATIVE)
  add_compile_options(-march=native)
endif()
# The fuzz build: everything instrumented for coverage (libFuzzer) and checked by
# AddressSanitizer and UndefinedBehaviorSanitizer; any sanitizer report aborts the run.
if(PENUMBRA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PENUMBRA_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(PENUMBRA_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(-fsanitize=fuzzer-no-link ${PENUMBRA_SANITIZERS} -g)
  add_link_options(${PENUMBRA_SANITIZERS})
endif()
# The sanitized build (docs/sanitizers.md, scripts/test-sanitized.sh): penumbra's code, its
# programs and its tests under ASan and UBSan (gcc or clang); any UBSan report aborts.
# The Debian libraries it links stay uninstrumented.
if(PENUMBRA_SANITIZE)
  if(PENUMBRA_FUZZ)
    message(FATAL_ERROR "PENUMBRA_FUZZ already builds with the sanitizers; leave PENUMBRA_SANITIZE off")
  endif()
  set(PENUMBRA_SANITIZERS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_options(${PENUMBRA_SANITIZERS})
  add_link_options(${PENUMBRA_SANITIZERS})
endif()

# The library: one folder per concept (docs/design.md section 2), every source named
# (tests/library/cmake_lists_test.cpp checks that none is left out).
set(PENUMBRA_SOURCES
  src/penumbra/accel/embree_scene.cpp
  src/penumbra/bsdf/bsdf.cpp
  src/penumbra/bsdf/ggx.cpp
  src/penumbra/denoise/bilateral.cpp
  src/penumbra/denoise/denoise_options.cpp
  src/penumbra/denoise/denoiser.cpp
  src/penumbra/denoise/noise_estimate.cpp
  src/penumbra/image/comparison.cpp
  src/penumbra/image/convolution.cpp
  src/penumbra/image/error_image.cpp
  src/penumbra/image/flip.cpp
  src/penumbra/image/image.cpp
  src/penumbra/image/image_io.cpp
  src/penumbra/image/metrics.cpp
  src/penumbra/image/srgb.cpp
  src/penumbra/image/ssim.cpp
  src/penumbra/lights/area_light.cpp
  src/penumbra/lights/light_texture.cpp
  src/penumbra/ltc/ltc.cpp
  src/penumbra/ltc/ltc_fit.cpp
  src/penumbra/ltc/ltc_polygon_sampler.cpp
  src/penumbra/ltc/ltc_table.cpp
  src/penumbra/ltc/polygon_integral.cpp
  src/penumbra/math/blue_noise.cpp
  src/penumbra/math/power_spectrum.cpp
  src/penumbra/math/ray.cpp
  src/penumbra/math/sampling.cpp
  src/penumbra/math/screen_sampler.cpp
  src/penumbra/math/transform.cpp
  src/penumbra/profile/frame_bench.cpp
  src/penumbra/render/analytic.cpp
  src/penumbra/render/analytic_simd.cpp
  src/penumbra/render/camera.cpp
  src/penumbra/render/cost_estimate.cpp
  src/penumbra/render/edge_antialias.cpp
  src/penumbra/render/edge_pixels.cpp
  src/penumbra/render/frame.cpp
  src/penumbra/render/gbuffer.cpp
  src/penumbra/render/gbuffer_simd.cpp
  src/penumbra/render/light_selection.cpp
  src/penumbra/render/lighting.cpp
  src/penumbra/render/methods.cpp
  src/penumbra/render/reference.cpp
  src/penumbra/render/sampling_simd.cpp
  src/penumbra/render/shadow_ray_mis.cpp
  src/penumbra/scene/gltf_accessors.cpp
  src/penumbra/scene/gltf_loader.cpp
  src/penumbra/scene/json_scene.cpp
  src/penumbra/scene/light_surface.cpp
  src/penumbra/scene/mesh_builder.cpp
  src/penumbra/scene/obj_loader.cpp
  src/penumbra/scene/scene.cpp
  src/penumbra/scene/texture.cpp
  src/penumbra/study/light_sweep.cpp
  src/penumbra/study/regions.cpp
  src/penumbra/study/report_html.cpp
  src/penumbra/study/study.cpp
  src/penumbra/study/svg_plot.cpp
  src/penumbra/study/temporal_study.cpp
  src/penumbra/temporal/camera_path.cpp
  src/penumbra/temporal/filter_scale.cpp
  src/penumbra/temporal/frame_pattern.cpp
  src/penumbra/temporal/reprojection.cpp
  src/penumbra/temporal/temporal_renderer.cpp
  src/penumbra/util/input_file.cpp
  src/penumbra/util/log.cpp
  src/penumbra/util/output_file.cpp
  src/penumbra/util/path.cpp
  src/penumbra/util/pixel_memory.cpp
  src/penumbra/util/progress.cpp
  src/penumbra/util/render_stats.cpp
  src/penumbra/util/simd_isa.cpp
  src/penumbra/view/display_image.cpp
  src/penumbra/view/light_edit.cpp
  src/penumbra/view/render_thread.cpp
  src/penumbra/view/view_camera.cpp
  src/penumbra/view/view_renderer.cpp
  src/penumbra/view/view_script.cpp
  src/penumbra/view/view_state.cpp
)
add_library(penumbra_lib STATIC ${PENUMBRA_SOURCES})
add_library(penumbra::penumbra ALIAS penumbra_lib)
target_compile_features(penumbra_lib PUBLIC cxx_std_20)  # its headers use C++20 (std::span, concepts)
set_target_properties(penumbra_lib PROPERTIES EXPORT_NAME penumbra OUTPUT_NAME penumbra)
target_include_directories(penumbra_lib PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The SIMD kernels repeat the scalar reference's float operations in its order; no fused
# multiply-adds (AVX2, AVX-512) so that they round alike (tests/render/analytic_simd_test.cpp).
# The denoiser's loops are compiled for AVX-512, AVX2 and the baseline (target_clones): the
# same, so that every clone gives the same bits.
set_source_files_properties(src/penumbra/render/analytic_simd.cpp src/penumbra/render/sampling_simd.cpp
  src/penumbra/render/edge_pixels.cpp src/penumbra/render/gbuffer_simd.cpp
  src/penumbra/denoise/bilateral.cpp src/penumbra/denoise/noise_estimate.cpp src/penumbra/denoise/denoiser.cpp
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(penumbra_lib PUBLIC
  embree TBB::tbb OpenEXR::OpenEXR PNG::PNG TinyGLTF::TinyGLTF
  tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json hwy::hwy ${STB_LIBRARY})
if(PENUMBRA_SANITIZE)
  # An instrumented static library needs the sanitizer runtimes wherever it is linked,
  # including out of tree through the installed package (tests/package).
  target_link_options(penumbra_lib INTERFACE ${PENUMBRA_SANITIZERS})
endif()

# The shortest use of the library (examples/minimal.cpp); examples/CMakeLists.txt builds it
# against an installed package instead.
add_executable(minimal examples/minimal.cpp)
target_link_libraries(minimal PRIVATE penumbra::penumbra)
set_target_properties(minimal PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Thin programs on top of the library.
add_executable(penumbra apps/penumbra.cpp)
target_link_libraries(penumbra PRIVATE penumbra_lib CLI11::CLI11)
set_target_properties(penumbra PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# `penumbra view` (docs/viewer.md): GLFW and OpenGL 3.3 for the window, Dear ImGui for the
# panel (Debian's libglfw3-dev and libimgui-dev, whose GLFW and OpenGL 3 backends ship as
# sources in its documentation folder and are compiled here). AUTO builds it when they are
# found, ON requires them (scripts/test.sh, CI), OFF leaves it out.
set(PENUMBRA_VIEWER AUTO CACHE STRING "Build the interactive viewer `penumbra view`: AUTO, ON or OFF")
set_property(CACHE PENUMBRA_VIEWER PROPERTY STRINGS AUTO ON OFF)
set(PENUMBRA_HAVE_VIEWER OFF)
if(NOT PENUMBRA_VIEWER STREQUAL "OFF")
  find_package(glfw3 3.3 QUIET)
  set(OpenGL_GL_PREFERENCE GLVND)
  find_package(OpenGL QUIET)
  find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui)
  find_library(IMGUI_LIBRARY imgui)
  find_path(IMGUI_BACKEND_DIR imgui_impl_glfw.cpp PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH)
  if(glfw3_FOUND AND OPENGL_FOUND AND IMGUI_INCLUDE_DIR AND IMGUI_LIBRARY AND IMGUI_BACKEND_DIR)
    set(PENUMBRA_HAVE_VIEWER ON)
  elseif(PENUMBRA_VIEWER STREQUAL "ON")
    message(FATAL_ERROR "PENUMBRA_VIEWER=ON needs GLFW 3.3, OpenGL and Dear ImGui with its backend sources "
                        "(scripts/install-deps.sh installs libglfw3-dev and libimgui-dev)")
  else()
    message(STATUS "penumbra view: not built (GLFW, OpenGL or Dear ImGui not found; scripts/install-deps.sh)")
  endif()
endif()
if(PENUMBRA_HAVE_VIEWER)
  add_library(penumbra_imgui_backends STATIC ${IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp
                                             ${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
  target_compile_options(penumbra_imgui_backends PRIVATE -w)  # not our code
  if(PENUMBRA_SANITIZE)
    # Debian's Dear ImGui 1.86 GL loader (imgui_impl_opengl3_loader.h, included here) stores
    # its 54 function pointers through `ptr[53]`, an array in a union with a struct of 54:
    # in bounds of the union, but UBSan's array-bounds check stops the viewer at start-up.
    # Not penumbra's code: that one check is off for this one file (docs/sanitizers.md).
    set_source_files_properties(${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=bounds)
  endif()
  target_include_directories(penumbra_imgui_backends PUBLIC ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends)
  target_link_libraries(penumbra_imgui_backends PUBLIC ${IMGUI_LIBRARY} glfw OpenGL::GL ${CMAKE_DL_LIBS})
  target_sources(penumbra PRIVATE apps/view/view_app.cpp apps/view/gl_frame.cpp apps/view/view_input.cpp
                                  apps/view/view_panel.cpp)
  target_link_libraries(penumbra PRIVATE penumbra_imgui_backends)
  message(STATUS "penumbra view: built (Dear ImGui backends from ${IMGUI_BACKEND_DIR})")
else()
  target_sources(penumbra PRIVATE apps/view/view_unavailable.cpp)
endif()

# Python bindings (docs/python.md): a module `penumbra` built with pybind11 (Debian's
# pybind11-dev, python3-dev, python3-numpy for the tests). AUTO builds it when pybind11 and
# Python are found, ON requires them (scripts/test.sh, CI), OFF leaves it out. The module is
# a shared object, so the static library it links is then compiled position-independent.
set(PENUMBRA_PYTHON AUTO CACHE STRING "Build the Python module `penumbra` (docs/python.md): AUTO, ON or OFF")
set_property(CACHE PENUMBRA_PYTHON PROPERTY STRINGS AUTO ON OFF)
set(PENUMBRA_HAVE_PYTHON OFF)
if(NOT PENUMBRA_PYTHON STREQUAL "OFF")
  # The tests and users need NumPy: when the python3 first on PATH has none (a pyenv shim,
  # say) and Debian's has it, Debian's is used (-DPython_EXECUTABLE=... chooses another).
  if(NOT DEFINED Python_EXECUTABLE)
    find_program(PENUMBRA_PATH_PYTHON python3)
    execute_process(COMMAND ${PENUMBRA_PATH_PYTHON} -c "import numpy" RESULT_VARIABLE path_python_numpy
                    OUTPUT_QUIET ERROR_QUIET)
    if(NOT path_python_numpy EQUAL 0 AND EXISTS /usr/bin/python3)
      set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the penumbra module is built for")
    endif()
  endif()
  find_package(Python 3.9 QUIET COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(PENUMBRA_HAVE_PYTHON ON)
  elseif(PENUMBRA_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "PENUMBRA_PYTHON=ON needs Python 3 with its headers and pybind11 "
                        "(scripts/install-deps.sh installs python3-dev, pybind11-dev and python3-numpy)")
  else()
    message(STATUS "penumbra Python module: not built (Python headers or pybind11 not found; scripts/install-deps.sh)")
  endif()
endif()
if(PENUMBRA_HAVE_PYTHON)
  set_target_properties(penumbra_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)
  message(STATUS "penumbra Python module: built for ${Python_EXECUTABLE} (${Python_VERSION})")
endif()

# The LTC fitter: writes src/penumbra/ltc/ltc_table_data.inc (see apps/ltc_fit.cpp).
add_executable(ltc-fit apps/ltc_fit.cpp)
target_link_libraries(ltc-fit PRIVATE penumbra_lib CLI11::CLI11)
set_target_properties(ltc-fit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The blue-noise generator: writes src/penumbra/math/blue_noise_data.inc (see apps/blue_noise.cpp).
add_executable(blue-noise apps/blue_noise.cpp)
target_link_libraries(blue-noise PRIVATE penumbra_lib CLI11::CLI11)
set_target_properties(blue-noise PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Google Benchmark programs (not part of the test suite: timings are reported, not asserted).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(penumbra_bench microbench/analytic_bench.cpp microbench/denoise_bench.cpp
                                microbench/gbuffer_bench.cpp microbench/shadow_rays_bench.cpp)
  target_link_libraries(penumbra_bench PRIVATE penumbra_lib benchmark::benchmark_main)
  target_compile_definitions(penumbra_bench PRIVATE PENUMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(penumbra_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

# `cmake --install build --prefix P`: the CLI, the library, its headers and a CMake package,
# so that find_package(penumbra) and penumbra::penumbra work from P.
install(TARGETS penumbra RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS penumbra_lib EXPORT penumbraTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY src/penumbra DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h" PATTERN "*.inc")
install(EXPORT penumbraTargets NAMESPACE penumbra:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/penumbra)
configure_package_config_file(cmake/penumbraConfig.cmake.in ${CMAKE_BINARY_DIR}/penumbraConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/penumbra)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/penumbraConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/penumbraConfig.cmake ${CMAKE_BINARY_DIR}/penumbraConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/penumbra)

if(PENUMBRA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(PENUMBRA_FUZZ)
  add_subdirectory(fuzz)
endif()
