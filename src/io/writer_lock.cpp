#include "io/writer_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "io/output_file.hpp"

namespace micarl {

WriterLock::WriterLock(const std::string& target) : path_(lock_path(target)) {
  while (true) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw OutputError("cannot write " + target + " (creating its lock " + path_ + "): " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      ::close(fd_);
      fd_ = -1;
      if (error == EWOULDBLOCK) throw OutputError("another run is writing " + target + " (it holds " + path_ + ")");
      throw OutputError("cannot lock " + path_ + ": " + std::strerror(error));
    }
    // The holder before us may have removed the lock file between our open and our flock: then
    // we hold a lock on a file nobody else sees, and try again on the current one.
    struct stat held, current;
    if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &current) == 0 && held.st_ino == current.st_ino &&
        held.st_dev == current.st_dev)
      return;
    ::close(fd_);
    fd_ = -1;
  }
}

WriterLock::~WriterLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still holding it: a waiting writer then retries on a new file
  ::close(fd_);
}

}  // namespace micarl
