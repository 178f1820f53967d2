#pragma once
// glTF 2.0 accessors (sec. 3.6.2) read into plain arrays: from a bufferView (strided or
// not), or zeros without one, with sparse substitutions applied; integer vertex data
// (KHR_mesh_quantization) converted to float. Every offset and count is checked against the
// buffer, and any problem is an InputError naming the file.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace tinygltf {
class Model;
struct Accessor;
}  // namespace tinygltf

namespace penumbra {

class GltfAccessors {
 public:
  GltfAccessors(const tinygltf::Model& model, std::string file) : model_(model), file_(std::move(file)) {}

  // Accessor 'index' as 'components' floats per element ('what' names it in errors).
  std::vector<float> Floats(int index, int components, const std::string& what) const;
  // Accessor 'index' as vertex indices, each checked to be below 'vertexCount'.
  std::vector<uint32_t> Indices(int index, size_t vertexCount, const std::string& what) const;

 private:
  [[noreturn]] void Fail(const std::string& problem) const;
  // The accessor's elements tightly packed, count x elementSize bytes.
  std::vector<uint8_t> Elements(const tinygltf::Accessor& accessor, size_t elementSize, const std::string& what) const;
  // 'count' elements 'stride' apart at 'byteOffset' in bufferView 'viewIndex' (its byteStride
  // if 'strided', else packed), checked to lie inside the view and its buffer.
  const uint8_t* ViewData(int viewIndex, size_t byteOffset, size_t count, size_t elementSize, bool strided,
                          size_t& stride, const std::string& what) const;

  const tinygltf::Model& model_;
  std::string file_;
};

}  // namespace penumbra
