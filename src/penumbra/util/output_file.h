#pragma once
// Output files written safely: a path is checked before any work (CheckOutputPath), and
// written to a temporary file in the same folder that is flushed to disk, checked and only
// then renamed onto the path (OutputFile). A failure anywhere leaves no output behind,
// neither the file nor its temporary.

#include <string>
#include <vector>

namespace penumbra {

// Throws InputError(path, ...) unless 'path' can be written: it must not be a folder, a
// device, a FIFO or another special file (rename would replace the node); not be a file
// this run reads (input_file.h: same device and inode, whatever the path says); and its
// folder must exist and be writable. A path that does not exist yet is fine.
void CheckOutputPath(const std::string& path);

// Throws InputError unless every path passes CheckOutputPath and no two of them name the
// same file (empty paths are skipped).
void CheckOutputPaths(const std::vector<std::string>& paths);

// A temporary file beside 'path' (".NAME.XXXXXX.tmp", created with O_EXCL and the usual
// permissions) that Commit() flushes, fsyncs, checks and renames onto 'path'; destroyed
// without a Commit(), it removes the temporary.
class OutputFile {
 public:
  // Checks 'path' (CheckOutputPath) and creates the temporary.
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // The output's name, and the temporary, for writers that open files by name (OpenEXR, fopen).
  const std::string& Path() const { return path_; }
  const std::string& TempPath() const { return temp_; }
  // Appends to the temporary; throws InputError(path, ...) on any failure (a full disk).
  void Write(const void* data, size_t bytes);
  // Makes the output: fsync, close, CheckOutputPath again (inputs read since the first
  // check), rename. Throws InputError(path, ...) and removes the temporary on failure.
  void Commit();

 private:
  friend void CommitAll(const std::vector<OutputFile*>& files);
  // Commit's two halves: fsync, close and check; then the rename.
  void Finish();
  void Rename();

  std::string path_, temp_;
  int fd_ = -1;
  bool committed_ = false;
};

// Several outputs made together, all or none (an image and its AOV side files): every one
// is flushed, closed and checked as Commit() does before any is renamed. If a rename still
// fails, the outputs renamed before it are undone: a file they replaced is put back (from a
// hard link made before the rename; where the file system has none, it stays replaced), a
// new one is removed. Throws InputError naming the output that failed.
void CommitAll(const std::vector<OutputFile*>& files);

// The whole of 'text' as the file 'path', through an OutputFile.
void WriteTextFileAtomically(const std::string& path, const std::string& text);

}  // namespace penumbra
