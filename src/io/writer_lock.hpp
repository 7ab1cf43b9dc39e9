// One writer per stored file: an exclusive flock(2) on FILE.lock, beside the target.
//
// Two runs of the same result (two `make` started a few seconds apart) would otherwise write the
// same temporary and rename each other's half-written file. The second one now exits 2 at once
// with "another run is writing FILE". The lock is released when the holder ends in any way (the
// kernel drops a dead process's flock), so a killed run never blocks the next one; the lock file
// is removed by the holder that completes.
#pragma once
#include <string>

namespace micarl {

class WriterLock {
 public:
  // Takes the lock of `target` or throws OutputError("another run is writing TARGET ...").
  explicit WriterLock(const std::string& target);
  ~WriterLock();
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

  static std::string lock_path(const std::string& target) { return target + ".lock"; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace micarl
