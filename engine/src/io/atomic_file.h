// Output files that are complete or absent (docs/reliability.md): a file written under a
// temporary name, synced and renamed into place (the directory synced after), and an
// append-only text file flushed line by line. Every write is checked; a failure (disk full,
// file size limit, permissions, a file where a directory should be) throws OutputError naming
// the path and the system's reason, and leaves no temporary file behind.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace wcf {

// Cannot write an output file: exit status kExitOutput (4).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "PATH: WHAT: strerror(errno)".
std::string io_error_text(const std::string& path, const std::string& what, int err);

// Flush a directory entry to disk (after a rename into it). Throws OutputError.
void sync_directory(const std::string& dir);

// Writes PATH.tmp; commit() syncs it, renames it to PATH and syncs the directory. Destroyed
// without commit() (an exception on the way), the temporary file is removed. durable = false
// skips both syncs: the file is still complete or absent after a killed process (the rename is
// atomic), but not necessarily after a crash of the machine.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path, bool durable = true);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void write(const void* data, std::size_t bytes);
  void commit();
  std::uint64_t bytes_written() const { return written_; }
  const std::string& tmp_path() const { return tmp_; }

 private:
  void flush_buffer();
  std::string path_, tmp_;
  bool durable_ = true;
  int fd_ = -1;
  std::uint64_t written_ = 0;
  std::string buf_;  // small-write buffer (field table, padding)
};

// An append-only file (run.log, log.csv). Each append() is one write(2) of whole lines, so
// a killed process leaves whole lines; sync() makes them durable (called before a checkpoint).
class AppendFile {
 public:
  AppendFile() = default;
  // Truncates PATH to `keep_bytes` (0: empty; a restart keeps what its checkpoint counted)
  // and appends after it. Throws OutputError, or InputError when the file is shorter than
  // keep_bytes (it was changed since the checkpoint).
  void open(const std::string& path, std::uint64_t keep_bytes);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  void append(const std::string& text);
  void sync();
  std::uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

}  // namespace wcf
