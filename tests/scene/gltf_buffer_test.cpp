// glTF buffers in external files read exactly their byteLength bytes (glTF 2.0 sec.
// 3.6.1.1: the file may be longer): a sparse file of gigabytes with a 48-byte buffer at its
// start loads in a child process whose address space has no room for the whole file, and
// a file shorter than its byteLength is one error naming the file and both sizes.

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "penumbra/scene/loaders.h"
#include "penumbra/util/error.h"

namespace penumbra {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// One triangle: three float corners (36 bytes) then three uint32 indices (12 bytes).
const std::vector<float> kCorners = {0, 0, 0, 1, 0, 0, 0, 1, 0};
const std::vector<uint32_t> kIndices = {0, 1, 2};
constexpr uint64_t kTriangleBytes = 48;

class GltfBuffers : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("penumbra_gltf_buffers_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // 'name'.bin: the triangle's 48 bytes, then zeros up to 'fileBytes' (a sparse file: no
  // disk is used), or only the first 'fileBytes' bytes if fewer.
  void WriteBin(const std::string& name, uint64_t fileBytes) const {
    {
      std::ofstream out(Path(name), std::ios::binary);
      out.write(reinterpret_cast<const char*>(kCorners.data()), 36);
      out.write(reinterpret_cast<const char*>(kIndices.data()), 12);
    }
    fs::resize_file(Path(name), fileBytes);
  }

  // A glTF file whose triangle comes from 'bin', read as buffer 0 of 'byteLength' bytes; with
  // 'twoBuffers', the indices come from buffer 1, the same file declared 48 bytes long.
  std::string WriteGltf(const std::string& bin, uint64_t byteLength, bool twoBuffers = false) const {
    const int indexBuffer = twoBuffers ? 1 : 0;
    json doc = {{"asset", {{"version", "2.0"}}},
                {"scene", 0},
                {"scenes", {{{"nodes", {0}}}}},
                {"nodes", {{{"mesh", 0}}}},
                {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
                {"accessors",
                 {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
                  {{"bufferView", 1}, {"componentType", 5125}, {"count", 3}, {"type", "SCALAR"}}}},
                {"bufferViews",
                 {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                  {{"buffer", indexBuffer}, {"byteOffset", 36}, {"byteLength", 12}}}},
                {"buffers", {{{"byteLength", byteLength}, {"uri", bin}}}}};
    if (twoBuffers) doc["buffers"].push_back({{"byteLength", kTriangleBytes}, {"uri", bin}});
    const std::string path = Path("scene.gltf");
    std::ofstream(path) << doc.dump(1);
    return path;
  }

  fs::path dir_;
};

// The triangle of WriteBin, or a description of what differs.
std::string CheckTriangle(const Scene& scene) {
  if (scene.mesh.TriangleCount() != 1) return std::to_string(scene.mesh.TriangleCount()) + " triangles";
  for (int i = 0; i < 3; ++i) {
    const Vec3f p = scene.mesh.positions[scene.mesh.indices[i]];
    if (p.x != kCorners[3 * i] || p.y != kCorners[3 * i + 1] || p.z != kCorners[3 * i + 2])
      return "corner " + std::to_string(i) + " differs";
  }
  return "";
}

// The virtual memory this process has mapped, in bytes (/proc/self/statm).
uint64_t MappedBytes() {
  std::ifstream statm("/proc/self/statm");
  uint64_t pages = 0;
  statm >> pages;
  return pages * uint64_t(::sysconf(_SC_PAGESIZE));
}

// Loads 'path' in a child process that may map only 'budget' bytes more than it has and
// must finish within 'seconds'; returns "" if the triangle loaded, else what went wrong.
std::string LoadInBoundedChild(const std::string& path, uint64_t budget, unsigned seconds) {
  int pipeFds[2];
  if (::pipe(pipeFds) != 0) return "pipe failed";
  const pid_t pid = ::fork();
  if (pid < 0) return "fork failed";
  if (pid == 0) {
    ::close(pipeFds[0]);
    const rlimit limit{MappedBytes() + budget, MappedBytes() + budget};
    ::setrlimit(RLIMIT_AS, &limit);
    ::alarm(seconds);  // SIGALRM ends a child that reads for too long
    std::string result;
    try {
      result = CheckTriangle(LoadGltf(path));
    } catch (const std::exception& e) {
      result = std::string("threw: ") + e.what();
    }
    if (!result.empty() && ::write(pipeFds[1], result.data(), result.size()) < 0) result = "?";
    ::_exit(result.empty() ? 0 : 1);
  }
  ::close(pipeFds[1]);
  std::string message;
  char chunk[512];
  for (ssize_t n; (n = ::read(pipeFds[0], chunk, sizeof chunk)) > 0;) message.append(chunk, size_t(n));
  ::close(pipeFds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status))
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (SIGALRM: over the time limit)";
  return WEXITSTATUS(status) == 0 ? "" : message;
}

// 256 MiB more than the process has: far less than either file below, plenty for the load.
constexpr uint64_t kBudget = uint64_t(256) << 20;

TEST_F(GltfBuffers, FileLongerThanTheSizeCapReadsOnlyByteLength) {
  // 3 GiB: beyond the 2 GiB cap on files read whole, and beyond the child's memory.
  WriteBin("big.bin", uint64_t(3) << 30);
  EXPECT_EQ(LoadInBoundedChild(WriteGltf("big.bin", kTriangleBytes), kBudget, 10), "");
}

TEST_F(GltfBuffers, FileWithinTheSizeCapReadsOnlyByteLength) {
  // Just under the 2 GiB cap: read whole, it would need 2 GiB in the child.
  WriteBin("big.bin", (uint64_t(2) << 30) - 1);
  EXPECT_EQ(LoadInBoundedChild(WriteGltf("big.bin", kTriangleBytes), kBudget, 10), "");
}

TEST_F(GltfBuffers, TwoBuffersOfOneFileReadTheirOwnLengths) {
  // Buffer 0 declares the corners only (36 bytes), buffer 1 the whole triangle (48).
  WriteBin("tri.bin", uint64_t(1) << 20);
  const Scene scene = LoadGltf(WriteGltf("tri.bin", 36, true));
  EXPECT_EQ(CheckTriangle(scene), "");
}

TEST_F(GltfBuffers, FileShorterThanByteLengthIsOneErrorWithBothSizes) {
  WriteBin("short.bin", 40);
  const std::string gltf = WriteGltf("short.bin", kTriangleBytes);
  try {
    LoadGltf(gltf);
    ADD_FAILURE() << "loaded a 40-byte file as a 48-byte buffer";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              gltf + ": " + Path("short.bin") + ": is 40 bytes, shorter than buffer 0's byteLength of 48 bytes");
  }
}

TEST_F(GltfBuffers, ZeroByteLengthIsRefused) {
  WriteBin("tri.bin", kTriangleBytes);
  try {
    LoadGltf(WriteGltf("tri.bin", 0));
    ADD_FAILURE() << "loaded a buffer of byteLength 0";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("byteLength of 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace penumbra
