#pragma once
// Input files opened safely: regular files only (a FIFO would hang the reader, a folder or a
// device has no size), their size known before anything is read, and a size cap with a
// clear message instead of std::bad_alloc. Every failure is an InputError naming the file.
//
// The CLI also asks these functions to remember every file it reads (TrackInputFiles), so
// that no output of the run can replace one of its inputs (output_file.h).

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace penumbra {

// The largest input file penumbra reads: 2 GiB (docs/scenes.md).
inline constexpr uint64_t MaxInputFileBytes = uint64_t(2) << 30;
// For a file of which only a declared prefix is read (a glTF buffer): no cap on its size.
inline constexpr uint64_t AnyFileSize = UINT64_MAX;

// A file's identity: two paths name the same file when both fields agree.
struct FileId {
  dev_t device = 0;
  ino_t inode = 0;
  bool operator==(const FileId&) const = default;
};

// Throws InputError(path, ...) unless 'path' is a regular file (after symbolic links) of
// at most 'maxBytes' bytes: "no such file", "is a folder, not a file", "is not a regular
// file (a FIFO)", "is N bytes, more than the limit of M". Returns its size. Never blocks.
uint64_t CheckInputFile(const std::string& path, uint64_t maxBytes = MaxInputFileBytes);

// An open, checked input file (the descriptor is closed by the destructor).
class InputFile {
 public:
  // Opens without blocking (O_NONBLOCK, so that a FIFO cannot hang us), then checks as
  // CheckInputFile does on what was opened.
  explicit InputFile(const std::string& path, uint64_t maxBytes = MaxInputFileBytes);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  uint64_t Size() const { return size_; }
  FileId Id() const { return id_; }
  int Descriptor() const { return fd_; }
  // Hands the descriptor over (to fdopen); the destructor then leaves it open.
  int Release();
  // Throws, as the constructor does, if the file is larger than 'maxBytes' (for a file
  // opened with a larger cap once it is known to be read whole).
  void CheckSize(uint64_t maxBytes) const;
  // Reads the first 'count' bytes (count <= Size()); throws if the file is shorter. Only
  // these are read and allocated, however long the file is.
  std::vector<unsigned char> Read(uint64_t count);

 private:
  std::string path_;
  int fd_ = -1;
  uint64_t size_ = 0;
  FileId id_;
};

// The whole file, checked as above.
std::vector<unsigned char> ReadInputFile(const std::string& path, uint64_t maxBytes = MaxInputFileBytes);
std::string ReadInputText(const std::string& path, uint64_t maxBytes = MaxInputFileBytes);

// "2 GiB", "144 bytes": a size for messages.
std::string ByteCount(uint64_t bytes);

// While tracking is on (the CLI turns it on), every file checked or opened above is
// remembered; output_file.h refuses to write onto any of them.
void TrackInputFiles(bool on);
// Remembers 'path' (if it exists) as an input of this run, whether or not tracking is on.
void AddTrackedInput(const std::string& path);
struct TrackedInput {
  std::string path;
  FileId id;
};
std::vector<TrackedInput> TrackedInputs();
void ClearTrackedInputs();

}  // namespace penumbra
