# The Python package `penumbra` (docs/python.md): the compiled core penumbra._core
# (core.cpp, pybind11) beside the package's Python half (penumbra/__init__.py), laid out in
# build/python so that PYTHONPATH=build/python imports it.
set(PENUMBRA_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/penumbra)
pybind11_add_module(penumbra_python MODULE core.cpp)
target_link_libraries(penumbra_python PRIVATE penumbra_lib)
target_compile_definitions(penumbra_python PRIVATE PENUMBRA_VERSION="${PROJECT_VERSION}")
set_target_properties(penumbra_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${PENUMBRA_PYTHON_DIR})
configure_file(penumbra/__init__.py ${PENUMBRA_PYTHON_DIR}/__init__.py COPYONLY)

# `cmake --install`: the package under lib/python3/dist-packages (Debian's layout; set
# PENUMBRA_PYTHON_INSTALL_DIR for another).
set(PENUMBRA_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE PATH
    "Where `cmake --install` puts the Python package penumbra, relative to the prefix")
install(TARGETS penumbra_python LIBRARY DESTINATION ${PENUMBRA_PYTHON_INSTALL_DIR}/penumbra)
install(FILES penumbra/__init__.py DESTINATION ${PENUMBRA_PYTHON_INSTALL_DIR}/penumbra)
