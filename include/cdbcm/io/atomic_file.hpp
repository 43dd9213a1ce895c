#pragma once
// Replacing a file so that a crash, a kill or a full disk never leaves it half written. The new
// contents go to a temporary file beside the target (the same directory, hence the same
// filesystem, which rename() needs to be atomic), are forced to the disk with fsync, and
// rename() swaps the temporary in; the directory is then synced so that the rename itself
// survives a power loss. A reader sees the old file or the new one, never a mix, and a failed
// write leaves the old file as it was and no temporary behind.
//
// The replaced file keeps the permission bits of the old one. A symbolic link at the target is
// replaced by a regular file (rename() acts on the name, not on what it points to). POSIX only.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "cdbcm/error.hpp"

namespace cdbcm::io {

namespace detail {

// Built by appending: GCC 12 warns falsely (-Wrestrict) on "'" + std::string at -O2.
inline std::string quoted(const std::filesystem::path& p) {
  std::string text(1, '\'');
  text += p.native();
  text += '\'';
  return text;
}

// strerror's text for an errno value.
inline std::string errno_text(int error) {
  return std::generic_category().message(error);
}

// Writes all of [data, data + size) to fd, resuming after signals and short writes. Returns 0,
// or the errno of the failure.
inline int write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ::ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;  // a regular file never accepts nothing; do not spin
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return 0;
}

// An output buffer over a POSIX descriptor, so that a callback can stream megabytes without
// the whole content being held in memory first. A failed write is kept as its errno (the
// stream only learns "bad"), for the caller's message.
class fd_streambuf : public std::streambuf {
 public:
  explicit fd_streambuf(int fd) : fd_(fd), buffer_(std::size_t{1} << 16) { reset_put_area(); }
  int error() const noexcept { return error_; }

 protected:
  int_type overflow(int_type ch) override {
    if (sync() != 0) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }

  // Large blocks skip the buffer: copying them through it would only cost time.
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n < static_cast<std::streamsize>(buffer_.size())) return std::streambuf::xsputn(s, n);
    if (sync() != 0) return 0;
    error_ = write_all(fd_, s, static_cast<std::size_t>(n));
    return error_ == 0 ? n : 0;
  }

  int sync() override {
    if (error_ != 0) return -1;
    error_ = write_all(fd_, pbase(), static_cast<std::size_t>(pptr() - pbase()));
    reset_put_area();
    return error_ == 0 ? 0 : -1;
  }

 private:
  void reset_put_area() { setp(buffer_.data(), buffer_.data() + buffer_.size()); }

  int fd_;
  int error_ = 0;
  std::vector<char> buffer_;
};

// The temporary beside the target: created exclusively (never another writer's file), closed
// and removed by the destructor unless commit() renamed it over the target.
class temporary_file {
 public:
  explicit temporary_file(const std::filesystem::path& target) : target_(target) {
    if (target.filename().empty())
      throw input_error(target.string(), "names a directory, not a file to write");
    directory_ = target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
    open_exclusive();
    // A throwing constructor runs no destructor, so this one cleans up after itself.
    try {
      keep_permissions_of_target();
    } catch (...) {
      ::close(fd_);
      ::unlink(path_.c_str());
      throw;
    }
  }

  temporary_file(const temporary_file&) = delete;
  temporary_file& operator=(const temporary_file&) = delete;

  ~temporary_file() {
    if (fd_ >= 0) ::close(fd_);
    if (!renamed_) ::unlink(path_.c_str());
  }

  int fd() const noexcept { return fd_; }

  [[noreturn]] void fail(const std::string& what, int error) const {
    throw std::runtime_error("cannot write " + quoted(target_) + ": " + what + " " + quoted(path_) + ": " +
                             errno_text(error));
  }

  // Makes the contents durable, then swaps them in. Only the directory sync can fail after the
  // rename; the target then already holds the new contents, which the message says.
  void commit() {
    if (::fsync(fd_) != 0) fail("fsync of", errno);
    const int closed = ::close(fd_);
    fd_ = -1;
    if (closed != 0) fail("close of", errno);
    if (::rename(path_.c_str(), target_.c_str()) != 0) {
      const int error = errno;
      throw std::runtime_error("cannot write " + quoted(target_) + ": rename of " + quoted(path_) +
                               " over it failed: " + errno_text(error));
    }
    renamed_ = true;
    sync_directory();
  }

 private:
  void open_exclusive() {
    static std::atomic<unsigned long> counter{0};
    // The pid keeps processes apart, the counter threads of one process; a stale temporary
    // left by a killed run with a reused pid only costs another try.
    for (int attempt = 0; attempt < 100; ++attempt) {
      path_ = target_;
      path_ += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
      fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd_ >= 0) return;
      const int error = errno;
      if (error == EEXIST || error == EINTR) continue;
      if (error == ENOENT || error == ENOTDIR)
        throw input_error(target_.string(), "cannot write: directory " + quoted(directory_) +
                                                " does not exist (" + errno_text(error) + ")");
      fail("creation of", error);
    }
    fail("creation of a temporary such as", EEXIST);
  }

  void keep_permissions_of_target() {
    struct ::stat old_file {};
    if (::stat(target_.c_str(), &old_file) != 0 || !S_ISREG(old_file.st_mode)) return;
    if (::fchmod(fd_, old_file.st_mode & 07777) != 0) fail("fchmod of", errno);
  }

  void sync_directory() const {
    const int dir = ::open(directory_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    int error = 0;
    if (dir < 0) {
      error = errno;
    } else {
      // EINVAL: the filesystem cannot sync directories (some network and FUSE ones); the rename
      // is then as durable as that filesystem makes it, and nothing more can be done here.
      if (::fsync(dir) != 0 && errno != EINVAL) error = errno;
      ::close(dir);
    }
    if (error != 0)
      throw std::runtime_error(quoted(target_) + " was replaced, but the sync of its directory " +
                               quoted(directory_) +
                               " failed, so the rename may not survive a crash: " + errno_text(error));
  }

  std::filesystem::path target_, directory_, path_;
  int fd_ = -1;
  bool renamed_ = false;
};

}  // namespace detail

/// Replaces `target` by `contents`: afterwards the file holds exactly `contents`, and at no
/// moment does it hold anything but the old contents or the new. Throws input_error (naming
/// the target) when its directory does not exist, std::runtime_error naming the file and the
/// system's reason for any other failure, in which case the old file is untouched.
inline void write_file_atomically(const std::filesystem::path& target, std::string_view contents) {
  detail::temporary_file temporary(target);
  if (const int error = detail::write_all(temporary.fd(), contents.data(), contents.size()); error != 0)
    temporary.fail("write to", error);
  temporary.commit();
}

/// As above, with the contents streamed by `write_contents`. If the callback throws, its
/// exception propagates and the old file is untouched; a stream the callback leaves failed
/// (for example by a failed formatting) is an error too, since the contents are then unknown.
inline void write_file_atomically(const std::filesystem::path& target,
                                  const std::function<void(std::ostream&)>& write_contents) {
  detail::temporary_file temporary(target);
  {
    detail::fd_streambuf buffer(temporary.fd());
    std::ostream out(&buffer);
    write_contents(out);
    out.flush();
    if (buffer.error() != 0) temporary.fail("write to", buffer.error());
    if (!out)
      throw std::runtime_error("cannot write " + detail::quoted(target) +
                               ": the stream was left in a failed state while writing the contents");
  }
  temporary.commit();
}

}  // namespace cdbcm::io
