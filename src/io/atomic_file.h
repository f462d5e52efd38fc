// Writing files so that nobody ever sees a partial one, and no interrupted run leaves one behind:
// every file the program writes (images, statistics, CSV) goes through writeAtomically().
//
// The data goes to an unnamed temporary file in the target's directory (Linux O_TMPFILE), which
// vanishes by itself if the process dies, and is linked in place of the target once complete (a
// rename, so readers see the old file or the new one). Where the file system has no O_TMPFILE the
// temporary has a name, `.raymarch-HOST-NS-PID-N.tmp` (also when the environment has
// RAYMARCH_NO_TMPFILE=1, for testing): it is removed on every error and on a cancelled write, and
// a later write into the same directory removes those this host and PID namespace left whose
// process no longer runs (never another machine's or container's: a shared directory stays safe).
// A target that is a symbolic link is written through: the file it leads to is replaced, the link
// kept. A target that is a character device or a named pipe (`/dev/null`, `/dev/stdout`, a FIFO a
// program reads) is written into directly, never replaced (a pipe that no process reads is an
// error; formats that seek, such as EXR, need a regular file); a block device, a socket or a
// directory is refused. Errors name the user's path, never a temporary's.
#pragma once

#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>

namespace rm::io {

class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A write stopped because its cancel flag was raised (nothing was written).
class Interrupted : public FileError {
 public:
  Interrupted() : FileError("interrupted") {}
};

// The file a write to `path` replaces: `path`, or where its symbolic links lead.
std::string resolveOutput(const std::string& path);

// Throws FileError unless `path` could be written: its directory exists and is writable, and it is
// not itself a directory. For checking outputs before a long render.
void checkWritable(const std::string& path);

// Calls write(fd) with a new, empty file open for writing (seekable) in the target's directory,
// then puts it in place of `path`. On any failure, or Interrupted from `write`, nothing is left
// behind, an existing file at `path` stays as it was, and a FileError "cannot write 'path': reason"
// is thrown (Interrupted is rethrown as it is). `cancel` is checked once more when the data is on
// disk, just before the file is put in place (a signal during the final flush still discards it).
void writeAtomically(const std::string& path, const std::function<void(int fd)>& write,
                     const std::atomic<bool>* cancel = nullptr);

void writeTextFile(const std::string& path, const std::string& text,
                   const std::atomic<bool>* cancel = nullptr);

// Writes all of data to fd (retrying short writes); throws FileError with errno's text.
void writeAll(int fd, const void* data, size_t size);

// Throws Interrupted when `cancel` is set.
inline void checkCancel(const std::atomic<bool>* cancel) {
  if (cancel && cancel->load(std::memory_order_relaxed)) throw Interrupted();
}

}  // namespace rm::io
