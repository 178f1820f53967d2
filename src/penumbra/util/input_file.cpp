#include "penumbra/util/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "penumbra/util/error.h"

namespace penumbra {

namespace {

std::mutex trackedMutex;
bool tracking = false;
std::vector<TrackedInput> tracked;

void Track(const std::string& path, const struct stat& st, bool always) {
  std::lock_guard<std::mutex> lock(trackedMutex);
  if (!tracking && !always) return;
  const FileId id{st.st_dev, st.st_ino};
  for (const TrackedInput& t : tracked)
    if (t.id == id) return;
  tracked.push_back({path, id});
}

// The problem with a file of this size, or "" when it is within the cap.
std::string SizeProblem(uint64_t bytes, uint64_t maxBytes) {
  if (bytes <= maxBytes) return "";
  return "is " + ByteCount(bytes) + ", more than the " + ByteCount(maxBytes) + " penumbra reads from one file";
}

// The problem with a file of this type and size, or "" when it can be read.
std::string Problem(const struct stat& st, uint64_t maxBytes) {
  if (S_ISDIR(st.st_mode)) return "is a folder, not a file";
  if (S_ISFIFO(st.st_mode)) return "is a FIFO (named pipe), not a regular file";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "is a device, not a regular file";
  if (S_ISSOCK(st.st_mode)) return "is a socket, not a regular file";
  if (!S_ISREG(st.st_mode)) return "is not a regular file";
  return SizeProblem(uint64_t(st.st_size), maxBytes);
}

[[noreturn]] void FailOpen(const std::string& path, int error) {
  if (error == ENOENT || error == ENOTDIR) throw InputError(path, "no such file");
  throw InputError(path, std::string("cannot open: ") + std::strerror(error));
}

}  // namespace

std::string ByteCount(uint64_t bytes) {
  const char* units[] = {"KiB", "MiB", "GiB", "TiB"};
  if (bytes < 1024) return std::to_string(bytes) + (bytes == 1 ? " byte" : " bytes");
  double v = double(bytes);
  int u = -1;
  while (v >= 1024 && u < 3) v /= 1024, ++u;
  char text[32];
  std::snprintf(text, sizeof text, v == std::floor(v) ? "%.0f %s" : "%.1f %s", v, units[u]);
  return text;
}

uint64_t CheckInputFile(const std::string& path, uint64_t maxBytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) FailOpen(path, errno);
  if (const std::string problem = Problem(st, maxBytes); !problem.empty()) throw InputError(path, problem);
  Track(path, st, false);
  return uint64_t(st.st_size);
}

InputFile::InputFile(const std::string& path, uint64_t maxBytes) : path_(path) {
  do fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  while (fd_ < 0 && errno == EINTR);
  if (fd_ < 0) FailOpen(path, errno);
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int error = errno;
    ::close(fd_);
    FailOpen(path, error);
  }
  if (const std::string problem = Problem(st, maxBytes); !problem.empty()) {
    ::close(fd_);
    throw InputError(path, problem);
  }
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
  size_ = uint64_t(st.st_size);
  id_ = {st.st_dev, st.st_ino};
  Track(path, st, false);
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

int InputFile::Release() {
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

void InputFile::CheckSize(uint64_t maxBytes) const {
  if (const std::string problem = SizeProblem(size_, maxBytes); !problem.empty()) throw InputError(path_, problem);
}

std::vector<unsigned char> InputFile::Read(uint64_t count) {
  if (count > size_) throw InputError(path_, "cannot read " + ByteCount(count) + " from a file of " + ByteCount(size_));
  std::vector<unsigned char> data(count);
  uint64_t done = 0;
  while (done < count) {
    const ssize_t n = ::read(fd_, data.data() + done, size_t(std::min<uint64_t>(count - done, uint64_t(1) << 30)));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path_, std::string("cannot read: ") + std::strerror(errno));
    if (n == 0)
      throw InputError(path_, "ended after " + ByteCount(done) + " of " + ByteCount(count) + " (changed while read?)");
    done += uint64_t(n);
  }
  return data;
}

std::vector<unsigned char> ReadInputFile(const std::string& path, uint64_t maxBytes) {
  InputFile file(path, maxBytes);
  return file.Read(file.Size());
}

std::string ReadInputText(const std::string& path, uint64_t maxBytes) {
  const std::vector<unsigned char> bytes = ReadInputFile(path, maxBytes);
  return std::string(bytes.begin(), bytes.end());
}

void TrackInputFiles(bool on) {
  std::lock_guard<std::mutex> lock(trackedMutex);
  tracking = on;
}

void AddTrackedInput(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) Track(path, st, true);
}

std::vector<TrackedInput> TrackedInputs() {
  std::lock_guard<std::mutex> lock(trackedMutex);
  return tracked;
}

void ClearTrackedInputs() {
  std::lock_guard<std::mutex> lock(trackedMutex);
  tracked.clear();
}

}  // namespace penumbra
