#include "io/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace rm::io {
namespace fs = std::filesystem;

namespace {

std::atomic<unsigned> gTemporaryCounter{0};

std::string errnoText(int e) { return std::strerror(e); }

fs::path directoryOf(const fs::path& target) {
  return target.has_parent_path() ? target.parent_path() : fs::path(".");
}

// Who we are in a temporary's name: the host and the PID namespace (a shared directory may be
// written by other machines, or other containers of this one, whose process numbers mean nothing
// here), letters, digits, '.' and '-' only, at most 64 bytes.
const std::string& ownerTag() {
  static const std::string tag = [] {
    char host[256] = {};
    if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
    std::string t;
    for (const char* c = host; *c && t.size() < 48; ++c)
      t.push_back(std::isalnum(static_cast<unsigned char>(*c)) || *c == '.' || *c == '-' ? *c
                                                                                         : '_');
    if (t.empty()) t = "host";
    struct stat ns {};
    t.append("-").append(std::to_string(::stat("/proc/self/ns/pid", &ns) == 0 ? ns.st_ino : 0));
    return t;
  }();
  return tag;
}

// A short temporary name of ours, whatever the length of the target's (names are at most 255
// bytes; a target's own name may already be 251): `.raymarch-TAG-PID-N.tmp`.
std::string temporaryName() {
  return ".raymarch-" + ownerTag() + "-" + std::to_string(::getpid()) + "-" +
         std::to_string(gTemporaryCounter.fetch_add(1)) + ".tmp";
}

// Removes temporaries in `dir` that this host and PID namespace left (`.raymarch-TAG-PID-N.tmp`
// with our tag and a PID that no longer runs): what a killed run with named temporaries left.
// Another host's, or another container's, are never touched: their process may be running.
void removeStaleTemporaries(const fs::path& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  const std::string prefix = ".raymarch-" + ownerTag() + "-";
  const std::string self = std::to_string(::getpid());
  while (dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.rfind(prefix, 0) != 0 || name.size() < prefix.size() + 7 ||
        name.compare(name.size() - 4, 4, ".tmp") != 0)
      continue;
    const size_t dash = name.find('-', prefix.size());
    if (dash == std::string::npos) continue;
    const std::string pid = name.substr(prefix.size(), dash - prefix.size());
    if (pid.empty() || pid.size() > 9 || pid == self ||
        pid.find_first_not_of("0123456789") != std::string::npos)
      continue;
    if (::kill(static_cast<pid_t>(std::stol(pid)), 0) == -1 && errno == ESRCH)
      ::unlink((dir / name).c_str());
  }
  ::closedir(d);
}

// What kind of thing `target` is, where it exists and is not a regular file ("" otherwise).
enum class Existing { None, Regular, Directory, Stream, Other };
Existing existing(const fs::path& target, std::string& kind) {
  struct stat st {};
  if (::stat(target.c_str(), &st) != 0) return Existing::None;
  if (S_ISREG(st.st_mode)) return Existing::Regular;
  if (S_ISDIR(st.st_mode)) return kind = "a directory", Existing::Directory;
  if (S_ISCHR(st.st_mode)) return kind = "a character device", Existing::Stream;
  if (S_ISFIFO(st.st_mode)) return kind = "a named pipe", Existing::Stream;
  kind = S_ISBLK(st.st_mode) ? "a block device" : S_ISSOCK(st.st_mode) ? "a socket" : "not a file";
  return Existing::Other;
}

// A character device or named pipe is written into as it is (no temporary, no rename: that
// would replace the device or pipe with a file). A pipe nobody reads is an error, not a wait.
void writeStream(const std::string& path, const fs::path& target,
                 const std::function<void(int fd)>& write, const std::atomic<bool>* cancel) {
  const int fd = ::open(target.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    throw FileError(
        "cannot write '" + path + "': " +
        (e == ENXIO ? std::string("it is a named pipe that no process reads") : errnoText(e)));
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  try {
    checkCancel(cancel);
    write(fd);
  } catch (const Interrupted&) {
    ::close(fd);
    throw;
  } catch (const std::exception& e) {
    ::close(fd);
    const std::string why = e.what();
    throw FileError("cannot write '" + path + "': " + why +
                    (why == errnoText(ESPIPE) ? " (this format needs a regular file)" : ""));
  }
  ::close(fd);
}

}  // namespace

std::string resolveOutput(const std::string& path) {
  fs::path p(path);
  std::error_code ec;
  // Follow the chain of links (also to a target that does not exist yet).
  for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) break;
    p = to.is_absolute() ? to : directoryOf(p) / to;
  }
  return p.string();
}

void checkWritable(const std::string& path) {
  const fs::path target(resolveOutput(path));
  const fs::path dir = directoryOf(target);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw FileError("cannot write '" + path + "': the directory '" + dir.string() +
                    "' does not exist");
  std::string kind;
  switch (existing(target, kind)) {
    case Existing::Directory:
      throw FileError("cannot write '" + path + "': it is a directory");
    case Existing::Other:
      throw FileError("cannot write '" + path + "': it is " + kind +
                      ", not a file (an image or a report is written to a regular file, a "
                      "character device or a named pipe)");
    case Existing::Stream:
      if (::access(target.c_str(), W_OK) != 0)
        throw FileError("cannot write '" + path + "': " + errnoText(errno));
      return;  // written into as it is: its directory is not touched
    default:
      break;
  }
  if (::access(dir.c_str(), W_OK) != 0)
    throw FileError("cannot write '" + path + "': the directory '" + dir.string() +
                    "' is not writable (" + errnoText(errno) + ")");
}

void writeAll(int fd, const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw FileError(errnoText(errno));
    }
    p += n;
    size -= static_cast<size_t>(n);
  }
}

void writeAtomically(const std::string& path, const std::function<void(int fd)>& write,
                     const std::atomic<bool>* cancel) {
  checkWritable(path);
  const fs::path target(resolveOutput(path));
  std::string kind;
  if (existing(target, kind) == Existing::Stream) return writeStream(path, target, write, cancel);
  const fs::path dir = directoryOf(target);
  removeStaleTemporaries(dir);

  // An unnamed file where the file system has them, else a named one (RAYMARCH_NO_TMPFILE=1
  // forces the named one, so that the tests can check that path too).
  std::string named;
  const char* noTmpfile = std::getenv("RAYMARCH_NO_TMPFILE");
  int fd = noTmpfile && std::string(noTmpfile) == "1"
               ? -1
               : ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
  if (fd < 0) {
    named = (dir / temporaryName()).string();
    fd = ::open(named.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0666);
    if (fd < 0) throw FileError("cannot write '" + path + "': " + errnoText(errno));
  }
  auto discard = [&] {
    ::close(fd);
    if (!named.empty()) ::unlink(named.c_str());
  };
  try {
    write(fd);
    if (::fsync(fd) != 0 && errno != EINVAL) throw FileError(errnoText(errno));
    checkCancel(cancel);
  } catch (const Interrupted&) {
    discard();
    throw;
  } catch (const std::exception& e) {
    discard();
    throw FileError("cannot write '" + path + "': " + e.what());
  } catch (...) {
    discard();
    throw;
  }
  if (named.empty()) {
    // Give the unnamed file a name of ours for the moment of the rename.
    named = (dir / temporaryName()).string();
    const std::string self = "/proc/self/fd/" + std::to_string(fd);
    if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, named.c_str(), AT_SYMLINK_FOLLOW) != 0 &&
        ::linkat(fd, "", AT_FDCWD, named.c_str(), AT_EMPTY_PATH) != 0) {
      const int e = errno;
      ::close(fd);
      throw FileError("cannot write '" + path + "': " + errnoText(e));
    }
  }
  ::close(fd);
  if (::rename(named.c_str(), target.c_str()) != 0) {
    const int e = errno;
    ::unlink(named.c_str());
    throw FileError("cannot write '" + path + "': " + errnoText(e));
  }
}

void writeTextFile(const std::string& path, const std::string& text,
                   const std::atomic<bool>* cancel) {
  writeAtomically(
      path, [&text](int fd) { writeAll(fd, text.data(), text.size()); }, cancel);
}

}  // namespace rm::io
