# The example built against an installed penumbra:
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=/where/penumbra/is/installed
#   cmake --build build-example && build-example/minimal SCENE out.exr
cmake_minimum_required(VERSION 3.25)
project(penumbra_minimal LANGUAGES CXX)
find_package(penumbra 0.1 REQUIRED)
add_executable(minimal minimal.cpp)
target_link_libraries(minimal PRIVATE penumbra::penumbra)
