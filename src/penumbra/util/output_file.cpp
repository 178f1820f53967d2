#include "penumbra/util/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

#include "penumbra/util/error.h"
#include "penumbra/util/input_file.h"

namespace penumbra {

namespace {

std::string Folder(const std::string& path) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  return folder.empty() ? "." : folder.string();
}

// What stays the same for two spellings of one path that need not exist yet.
std::string NormalPath(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
  return ec ? std::filesystem::absolute(path).lexically_normal().string() : p.string();
}

}  // namespace

void CheckOutputPath(const std::string& path) {
  if (path.empty()) throw InputError("\"\"", "an output file needs a name");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw InputError(path, "is a folder: the output must be a file");
    if (!S_ISREG(st.st_mode))
      throw InputError(path, "is a device, FIFO or other special file: penumbra writes only regular files");
    for (const TrackedInput& input : TrackedInputs())
      if (input.id == FileId{st.st_dev, st.st_ino})
        throw InputError(path, input.path == path
                                   ? std::string("is an input of this run: writing it would replace it")
                                   : "is the input '" + input.path + "' of this run: writing it would replace it");
  } else if (errno != ENOENT) {
    throw InputError(path, std::string("cannot write: ") + std::strerror(errno));
  }
  const std::string folder = Folder(path);
  struct stat dir {};
  if (::stat(folder.c_str(), &dir) != 0 || !S_ISDIR(dir.st_mode))
    throw InputError(path, "the output folder does not exist (" + folder + ")");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw InputError(path, "cannot write into the folder '" + folder + "': " + std::strerror(errno));
}

void CheckOutputPaths(const std::vector<std::string>& paths) {
  std::vector<std::string> seen;
  for (const std::string& path : paths) {
    if (path.empty()) continue;
    CheckOutputPath(path);
    const std::string normal = NormalPath(path);
    for (const std::string& other : seen)
      if (other == normal) throw InputError(path, "is named as two outputs of this run");
    seen.push_back(normal);
  }
}

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  CheckOutputPath(path_);
  // Temporary in the same folder, so that the rename stays on one file system.
  const std::filesystem::path p(path_);
  std::random_device random;
  for (int attempt = 0; fd_ < 0; ++attempt) {
    std::string name = p.filename().string();
    name.insert(0, 1, '.');
    name += '.';
    name += std::to_string(random() % 1000000);
    name += ".tmp";
    temp_ = (p.parent_path() / name).string();
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && (errno != EEXIST || attempt == 100))
      throw InputError(path_, std::string("cannot create a file beside it: ") + std::strerror(errno));
  }
}

OutputFile::~OutputFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(temp_.c_str());
}

void OutputFile::Write(const void* data, size_t bytes) {
  const char* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::write(fd_, p, bytes);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError(path_, std::string("cannot write: ") + std::strerror(n < 0 ? errno : ENOSPC));
    p += n;
    bytes -= size_t(n);
  }
}

void OutputFile::Finish() {
  // A full disk may show only now: fsync and close report what write() did not.
  const bool synced = ::fsync(fd_) == 0;
  const int syncError = errno;
  const bool closed = ::close(fd_) == 0;
  const int closeError = errno;
  fd_ = -1;
  if (!synced || !closed)
    throw InputError(path_, std::string("cannot write: ") + std::strerror(synced ? closeError : syncError));
  CheckOutputPath(path_);
}

void OutputFile::Rename() {
  if (::rename(temp_.c_str(), path_.c_str()) != 0)
    throw InputError(path_, std::string("cannot write: ") + std::strerror(errno));
  committed_ = true;
}

void OutputFile::Commit() {
  Finish();
  Rename();
}

void CommitAll(const std::vector<OutputFile*>& files) {
  for (OutputFile* file : files) file->Finish();
  // What each rename replaced: kept as a hard link beside it, to be put back.
  struct Replaced {
    bool existed = false;
    std::string backup;  // "" when nothing was replaced or no link could be made
  };
  std::vector<Replaced> replaced;
  const auto removeBackups = [&] {
    for (const Replaced& r : replaced)
      if (!r.backup.empty()) ::unlink(r.backup.c_str());
  };
  for (OutputFile* file : files) {
    Replaced r;
    struct stat st {};
    r.existed = ::stat(file->Path().c_str(), &st) == 0;
    r.backup = file->TempPath() + ".old";
    if (!r.existed || ::link(file->Path().c_str(), r.backup.c_str()) != 0) r.backup.clear();
    replaced.push_back(r);
    try {
      file->Rename();
    } catch (const InputError&) {
      // Undo the renames before this one, last first.
      for (size_t i = replaced.size() - 1; i-- > 0;) {
        const std::string& done = files[i]->Path();
        if (!replaced[i].backup.empty() && ::rename(replaced[i].backup.c_str(), done.c_str()) == 0)
          replaced[i].backup.clear();
        else if (!replaced[i].existed) ::unlink(done.c_str());
      }
      removeBackups();
      throw;
    }
  }
  removeBackups();
}

void WriteTextFileAtomically(const std::string& path, const std::string& text) {
  OutputFile file(path);
  file.Write(text.data(), text.size());
  file.Commit();
}

}  // namespace penumbra
