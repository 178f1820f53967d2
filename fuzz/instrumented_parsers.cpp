// The fuzz build's own copies of tinygltf and tinyobjloader, compiled from the very headers
// Debian's shared libraries were built from (libtinygltf-dev, libtinyobjloader-dev), so that
// libFuzzer sees the coverage of their parsers and the sanitizers check their memory
// accesses; the prebuilt libraries are not instrumented. The fuzz targets' own definitions
// come first at link time, so the loaders in penumbra_lib call these instead. stb_image
// stays Debian's (libstb), as in the normal build.

#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>

#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
