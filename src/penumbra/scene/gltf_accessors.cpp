#include "penumbra/scene/gltf_accessors.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>

#include "penumbra/util/error.h"

namespace penumbra {

namespace {

// The most elements penumbra makes up for an accessor without a bufferView (zeros), so that a
// few bytes of JSON cannot ask for gigabytes.
constexpr size_t MaxZeroFilledElements = size_t(1) << 24;

// Little-endian unsigned integer of 1, 2 or 4 bytes (glTF 2.0 sec. 3.6.2.2: data is little-endian).
uint32_t ReadUnsigned(const uint8_t* p, int size) {
  if (size == 1) return *p;
  if (size == 2) {
    uint16_t s;
    std::memcpy(&s, p, 2);
    return s;
  }
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// Size of an index component type (UNSIGNED_BYTE, _SHORT, _INT), 0 for any other.
int IndexSize(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return 4;
    default: return 0;
  }
}

// One vertex component as float: floats as they are, integers converted directly or, if the
// accessor is normalized, by glTF 2.0 sec. 3.11's rules (signed: max(c / (2^(n-1) - 1), -1);
// unsigned: c / (2^n - 1)). KHR_mesh_quantization allows all of these for positions, normals,
// tangents and texture coordinates. Returns false for another component type.
bool DecodeComponent(const uint8_t* p, int componentType, bool normalized, float& v) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: std::memcpy(&v, p, 4); return true;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: v = normalized ? *p / 255.0f : float(*p); return true;
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float s = float(int8_t(*p));
      v = normalized ? std::max(s / 127.0f, -1.0f) : s;
      return true;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t s;
      std::memcpy(&s, p, 2);
      v = normalized ? s / 65535.0f : float(s);
      return true;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t s;
      std::memcpy(&s, p, 2);
      v = normalized ? std::max(s / 32767.0f, -1.0f) : float(s);
      return true;
    }
    default: return false;
  }
}

}  // namespace

void GltfAccessors::Fail(const std::string& problem) const { throw InputError(file_, problem); }

const uint8_t* GltfAccessors::ViewData(int viewIndex, size_t byteOffset, size_t count, size_t elementSize, bool strided,
                                       size_t& stride, const std::string& what) const {
  if (viewIndex < 0 || viewIndex >= int(model_.bufferViews.size())) Fail(what + ": no valid bufferView");
  const tinygltf::BufferView& view = model_.bufferViews[viewIndex];
  if (view.buffer < 0 || view.buffer >= int(model_.buffers.size())) Fail(what + ": bufferView has no valid buffer");
  const tinygltf::Buffer& buffer = model_.buffers[view.buffer];
  stride = strided && view.byteStride ? view.byteStride : elementSize;
  if (stride < elementSize) Fail(what + ": byteStride smaller than the element size");
  if (count == 0) return nullptr;
  // Counts and offsets come from the file as 64-bit values, and sums and products of them can
  // wrap around (count 2^62 + 1 would pass and then throw std::length_error): compare by
  // subtraction and division, which cannot overflow.
  const size_t bufferSize = buffer.data.size();
  const bool inBounds = view.byteLength <= bufferSize && view.byteOffset <= bufferSize - view.byteLength &&
                        byteOffset <= view.byteLength && elementSize <= view.byteLength - byteOffset &&
                        count - 1 <= (view.byteLength - byteOffset - elementSize) / stride;
  if (!inBounds) Fail(what + ": accessor reads past the end of its buffer (buffer missing or truncated?)");
  return buffer.data.data() + view.byteOffset + byteOffset;
}

// The accessor's elements tightly packed, count x elementSize bytes, as glTF 2.0 sec. 3.6.2
// defines them: from the bufferView, or zeros without one (sec. 3.6.2.1), then with the
// sparse substitutions applied (sec. 3.6.2.3).
std::vector<uint8_t> GltfAccessors::Elements(const tinygltf::Accessor& accessor, size_t elementSize,
                                             const std::string& what) const {
  std::vector<uint8_t> out;
  if (accessor.bufferView >= 0) {
    size_t stride = 0;
    const uint8_t* data =
        ViewData(accessor.bufferView, accessor.byteOffset, accessor.count, elementSize, true, stride, what);
    out.resize(accessor.count * elementSize);  // no overflow: ViewData bounded it by the buffer
    for (size_t i = 0; i < accessor.count; ++i) std::memcpy(&out[i * elementSize], data + i * stride, elementSize);
  } else {
    if (accessor.count > MaxZeroFilledElements)
      Fail(what + ": an accessor without a bufferView of " + std::to_string(accessor.count) +
           " elements, more than the " + std::to_string(MaxZeroFilledElements) + " penumbra reads");
    out.assign(accessor.count * elementSize, 0);
  }
  if (!accessor.sparse.isSparse) return out;

  // Sparse: 'count' indices into the accessor and as many elements to put there, both
  // tightly packed (sparse bufferViews have no byteStride).
  const auto& sparse = accessor.sparse;
  if (sparse.count < 1 || uint64_t(sparse.count) > accessor.count)
    Fail(what + ": sparse count " + std::to_string(sparse.count) + " is not between 1 and the accessor's count");
  if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) Fail(what + ": negative sparse byteOffset");
  const int indexSize = IndexSize(sparse.indices.componentType);
  if (indexSize == 0) Fail(what + ": sparse indices must be unsigned integers");
  size_t stride = 0;
  const uint8_t* indices = ViewData(sparse.indices.bufferView, size_t(sparse.indices.byteOffset), size_t(sparse.count),
                                    size_t(indexSize), false, stride, what + " sparse indices");
  const uint8_t* values = ViewData(sparse.values.bufferView, size_t(sparse.values.byteOffset), size_t(sparse.count),
                                   elementSize, false, stride, what + " sparse values");
  for (size_t i = 0; i < size_t(sparse.count); ++i) {
    const uint32_t target = ReadUnsigned(indices + i * indexSize, indexSize);
    if (target >= accessor.count)
      Fail(what + ": sparse index " + std::to_string(target) + " out of range (" + std::to_string(accessor.count) +
           " elements)");
    std::memcpy(&out[size_t(target) * elementSize], values + i * elementSize, elementSize);
  }
  return out;
}

std::vector<float> GltfAccessors::Floats(int index, int components, const std::string& what) const {
  if (index < 0 || index >= int(model_.accessors.size())) Fail(what + ": accessor index out of range");
  const tinygltf::Accessor& accessor = model_.accessors[index];
  const int have = tinygltf::GetNumComponentsInType(accessor.type);
  if (have != components) Fail(what + ": expected " + std::to_string(components) + " components per element");
  const int componentSize = tinygltf::GetComponentSizeInBytes(accessor.componentType);
  if (componentSize <= 0) Fail(what + ": unknown component type");
  const size_t elementSize = size_t(componentSize) * components;
  const std::vector<uint8_t> data = Elements(accessor, elementSize, what);
  std::vector<float> out(accessor.count * components);
  for (size_t i = 0; i < out.size(); ++i)
    if (!DecodeComponent(&data[i * componentSize], accessor.componentType, accessor.normalized, out[i]))
      Fail(what + ": unsupported component type for vertex data");
  return out;
}

std::vector<uint32_t> GltfAccessors::Indices(int index, size_t vertexCount, const std::string& what) const {
  if (index < 0 || index >= int(model_.accessors.size())) Fail(what + ": index accessor out of range");
  const tinygltf::Accessor& accessor = model_.accessors[index];
  if (accessor.type != TINYGLTF_TYPE_SCALAR) Fail(what + ": indices must be scalars");
  const int size = IndexSize(accessor.componentType);
  if (size == 0) Fail(what + ": indices must be unsigned integers");
  const std::vector<uint8_t> data = Elements(accessor, size_t(size), what);
  std::vector<uint32_t> out(accessor.count);
  for (size_t i = 0; i < accessor.count; ++i) {
    const uint32_t v = ReadUnsigned(&data[i * size], size);
    if (v >= vertexCount)
      Fail(what + ": index " + std::to_string(v) + " out of range (" + std::to_string(vertexCount) + " vertices)");
    out[i] = v;
  }
  return out;
}

}  // namespace penumbra
