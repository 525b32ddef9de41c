#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/run_config.h"

namespace wcf {
namespace {

std::string parent_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string reason(int err) {
  std::string r = std::strerror(err);
  if (err == ENOSPC) r += " (disk full)";
  if (err == EFBIG) r += " (file size limit reached)";
  if (err == EDQUOT) r += " (disk quota exceeded)";
  return r;
}

// write(2) all of it, retrying on EINTR and short writes; errno on failure.
int write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (w == 0) return EIO;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return 0;
}

}  // namespace

std::string io_error_text(const std::string& path, const std::string& what, int err) {
  return path + ": " + what + ": " + reason(err);
}

void sync_directory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw OutputError(io_error_text(dir, "cannot open directory to sync it", errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  // Some file systems do not sync directories (EINVAL): the rename is then as durable as it gets.
  if (rc != 0 && err != EINVAL && err != EROFS)
    throw OutputError(io_error_text(dir, "cannot sync directory", err));
}

AtomicFile::AtomicFile(const std::string& path, bool durable)
    : path_(path), tmp_(path + ".tmp"), durable_(durable) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError(io_error_text(tmp_, "cannot create", errno));
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::flush_buffer() {
  if (buf_.empty()) return;
  const int err = write_all(fd_, buf_.data(), buf_.size());
  if (err != 0) throw OutputError(io_error_text(tmp_, "write failed", err));
  buf_.clear();
}

void AtomicFile::write(const void* data, std::size_t bytes) {
  if (fd_ < 0) throw OutputError(tmp_ + ": write after commit");
  const char* p = static_cast<const char*>(data);
  written_ += bytes;
  if (bytes < 4096) {
    buf_.append(p, bytes);
    if (buf_.size() >= (1u << 16)) flush_buffer();
    return;
  }
  flush_buffer();
  const int err = write_all(fd_, p, bytes);
  if (err != 0) throw OutputError(io_error_text(tmp_, "write failed", err));
}

void AtomicFile::commit() {
  flush_buffer();
  if (durable_ && ::fsync(fd_) != 0) throw OutputError(io_error_text(tmp_, "cannot sync", errno));
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    throw OutputError(io_error_text(tmp_, "close failed", err));
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    throw OutputError(io_error_text(path_, "cannot rename '" + tmp_ + "' to it", err));
  }
  if (durable_) sync_directory(parent_of(path_));
}

void AppendFile::open(const std::string& path, std::uint64_t keep_bytes) {
  path_ = path;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError(io_error_text(path, "cannot open for writing", errno));
  struct stat st;
  if (::fstat(fd_, &st) != 0) throw OutputError(io_error_text(path, "cannot stat", errno));
  if (static_cast<std::uint64_t>(st.st_size) < keep_bytes)
    throw InputError(path + ": has " + std::to_string(st.st_size) + " bytes, fewer than the " +
                     std::to_string(keep_bytes) +
                     " the checkpoint counted (the file was changed since the checkpoint)");
  if (::ftruncate(fd_, static_cast<off_t>(keep_bytes)) != 0)
    throw OutputError(io_error_text(path, "cannot truncate", errno));
  if (::lseek(fd_, static_cast<off_t>(keep_bytes), SEEK_SET) < 0)
    throw OutputError(io_error_text(path, "cannot seek", errno));
  size_ = keep_bytes;
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::append(const std::string& text) {
  if (fd_ < 0) throw OutputError(path_ + ": not open");
  const int err = write_all(fd_, text.data(), text.size());
  if (err != 0) {
    // drop a partial line so that the file keeps whole lines
    if (::ftruncate(fd_, static_cast<off_t>(size_)) == 0)
      ::lseek(fd_, static_cast<off_t>(size_), SEEK_SET);
    throw OutputError(io_error_text(path_, "write failed", err));
  }
  size_ += text.size();
}

void AppendFile::sync() {
  if (fd_ >= 0 && ::fsync(fd_) != 0) throw OutputError(io_error_text(path_, "cannot sync", errno));
}

}  // namespace wcf
