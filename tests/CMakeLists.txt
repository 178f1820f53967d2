find_package(GTest REQUIRED)
file(GLOB_RECURSE PENUMBRA_TEST_SOURCES CONFIGURE_DEPENDS *_test.cpp)
add_executable(penumbra_tests ${PENUMBRA_TEST_SOURCES} support/test_support.cpp render/render_helpers.cpp math/chi2.cpp)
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
