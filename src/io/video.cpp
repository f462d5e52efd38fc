#include "io/video.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/atomic_file.h"

namespace rm::io {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool executable(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

std::string fps(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

std::optional<VideoFormat> videoFormatOf(const std::string& path) {
  const std::string p = lower(path);
  auto ends = [&](const char* e) {
    const size_t n = std::strlen(e);
    return p.size() > n && p.compare(p.size() - n, n, e) == 0;
  };
  if (ends(".mp4")) return VideoFormat::Mp4;
  if (ends(".webm")) return VideoFormat::Webm;
  if (ends(".gif")) return VideoFormat::Gif;
  return std::nullopt;
}

std::optional<std::string> findFfmpeg() {
  if (const char* e = std::getenv("RAYMARCH_FFMPEG"); e && *e)
    return executable(e) ? std::optional<std::string>(e) : std::nullopt;
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    const std::string p = (dir.empty() ? "." : dir) + "/ffmpeg";
    if (executable(p)) return p;
  }
  return std::nullopt;
}

void checkVideoOutput(const std::string& path) {
  if (!videoFormatOf(path))
    throw FileError("--video " + path + ": expected a file ending in .mp4, .webm or .gif");
  if (const char* e = std::getenv("RAYMARCH_FFMPEG"); e && *e && !executable(e))
    throw FileError("--video " + path + ": RAYMARCH_FFMPEG is '" + e +
                    "', which is not an executable file");
  if (!findFfmpeg())
    throw FileError("--video " + path +
                    ": videos are encoded by ffmpeg, which is not installed (on Debian: "
                    "sudo apt-get install ffmpeg); the frames alone can be rendered without "
                    "--video");
  checkWritable(path);
}

void writeVideo(const std::string& path, const std::vector<std::string>& frames, double rate,
                const std::atomic<bool>* cancel,
                const std::function<void(size_t, size_t)>& progress) {
  const std::optional<VideoFormat> format = videoFormatOf(path);
  const std::optional<std::string> ffmpeg = findFfmpeg();
  if (!format || !ffmpeg) checkVideoOutput(path);
  writeAtomically(
      path,
      [&](int fd) {
        std::vector<std::string> args = {*ffmpeg, "-hide_banner", "-loglevel",  "error",
                                         "-f",    "image2pipe",   "-framerate", fps(rate),
                                         "-c:v",  "png",          "-i",         "-"};
        switch (*format) {
          case VideoFormat::Mp4:  // even sizes for 4:2:0
            args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264",
                                     "-pix_fmt", "yuv420p", "-crf", "18", "-f", "mp4"});
            break;
          case VideoFormat::Webm:
            args.insert(args.end(),
                        {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libvpx-vp9", "-pix_fmt",
                         "yuv420p", "-crf", "32", "-b:v", "0", "-f", "webm"});
            break;
          case VideoFormat::Gif:
            args.insert(args.end(), {"-filter_complex",
                                     "split[a][b];[a]palettegen=stats_mode=full[p];"
                                     "[b][p]paletteuse=dither=sierra2_4a",
                                     "-loop", "0", "-f", "gif"});
            break;
        }
        args.insert(args.end(), {"-y", "/dev/fd/3"});
        // Everything the child needs is made before fork (the process has threads: the child may
        // only call async-signal-safe functions), its descriptors moved to 10 and above so that
        // the dup2s onto 0-3 cannot clobber one another, whatever descriptors were open.
        std::vector<char*> argv;
        for (std::string& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        std::vector<int> owned;  // closed on every way out
        auto closeAll = [&] {
          for (int d : owned) ::close(d);
          owned.clear();
        };
        auto high = [&](int d) {
          const int h = ::fcntl(d, F_DUPFD_CLOEXEC, 10);
          if (d != fd) ::close(d);
          if (h < 0) {
            closeAll();
            throw FileError(std::string("cannot start ffmpeg: ") + std::strerror(errno));
          }
          owned.push_back(h);
          return h;
        };
        int in[2];
        if (::pipe(in) != 0) throw FileError(std::string("pipe: ") + std::strerror(errno));
        const int inRead = high(in[0]), inWrite = high(in[1]);
        FILE* errFile = std::tmpfile();
        if (!errFile) {
          closeAll();
          throw FileError(std::string("cannot start ffmpeg: ") + std::strerror(errno));
        }
        const int errFd = high(::dup(::fileno(errFile)));
        const int outFd = high(fd);
        const int nullFd = high(::open("/dev/null", O_WRONLY | O_CLOEXEC));
        const pid_t pid = ::fork();
        if (pid < 0) {
          closeAll();
          std::fclose(errFile);
          throw FileError(std::string("cannot start ffmpeg: ") + std::strerror(errno));
        }
        if (pid == 0) {
          // dup2 leaves the copies without close-on-exec; the originals (>= 10) close at exec.
          ::dup2(inRead, 0);
          ::dup2(nullFd, 1);
          ::dup2(errFd, 2);
          ::dup2(outFd, 3);
          ::execv(argv[0], argv.data());
          _exit(127);
        }
        ::close(inRead);
        owned.erase(std::find(owned.begin(), owned.end(), inRead));
        // ffmpeg stopping early closes the pipe: a write error, not a signal.
        struct sigaction ignore {
        }, old{};
        ignore.sa_handler = SIG_IGN;
        ::sigaction(SIGPIPE, &ignore, &old);
        // Waits for ffmpeg; a cancel (Ctrl-C) while it encodes stops it (SIGTERM, then SIGKILL
        // after 2 s) rather than waiting for it to finish.
        auto reap = [&] {
          int status = 0, waited = 0;
          bool stopped = false;
          for (;;) {
            const pid_t r = ::waitpid(pid, &status, WNOHANG);
            if (r == pid || (r < 0 && errno != EINTR)) break;
            if (cancel && cancel->load() && !stopped) ::kill(pid, SIGTERM), stopped = true;
            if (stopped && ++waited == 40) ::kill(pid, SIGKILL);
            ::usleep(50000);
          }
          ::sigaction(SIGPIPE, &old, nullptr);
          return status;
        };
        bool interrupted = false, pipeClosed = false;
        size_t sent = 0;  // frames ffmpeg took whole
        std::string unreadable;
        std::vector<char> buf(1 << 16);
        for (const std::string& f : frames) {
          if (cancel && cancel->load()) {
            interrupted = true;
            break;
          }
          const int src = ::open(f.c_str(), O_RDONLY | O_CLOEXEC);
          if (src < 0) {
            unreadable = "cannot read the frame '" + f + "': " + std::strerror(errno);
            break;
          }
          ssize_t n;
          while (!pipeClosed &&
                 ((n = ::read(src, buf.data(), buf.size())) > 0 || (n < 0 && errno == EINTR))) {
            ssize_t off = 0;
            while (n > 0 && off < n) {
              const ssize_t w = ::write(inWrite, buf.data() + off, static_cast<size_t>(n - off));
              if (w < 0 && errno == EINTR) continue;
              if (w <= 0) {
                pipeClosed = true;
                break;
              }
              off += w;
            }
          }
          ::close(src);
          if (pipeClosed) break;
          ++sent;
          if (progress) progress(sent, frames.size());
        }
        closeAll();  // ffmpeg sees the end of its input
        if (interrupted || !unreadable.empty()) ::kill(pid, SIGTERM);
        const int status = reap();
        std::string message;
        std::rewind(errFile);
        char line[512];
        while (std::fgets(line, sizeof line, errFile)) message += line;
        std::fclose(errFile);
        if (interrupted || (cancel && cancel->load())) throw Interrupted();
        if (!unreadable.empty()) throw FileError(unreadable);
        if (WIFEXITED(status) && WEXITSTATUS(status) == 127 && message.empty())
          throw FileError("cannot run ffmpeg ('" + *ffmpeg + "')");
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
          while (!message.empty() && std::isspace(static_cast<unsigned char>(message.back())))
            message.pop_back();
          throw FileError("ffmpeg failed" +
                          (message.empty() ? std::string() : ": " + message.substr(0, 800)));
        }
        // An ffmpeg that stops reading and still says it succeeded made a video without every
        // frame: that is a failure too (and so is one that wrote nothing).
        if (sent < frames.size())
          throw FileError("ffmpeg stopped reading after " + std::to_string(sent) + " of " +
                          std::to_string(frames.size()) +
                          " frames (and exited with status 0): the video would miss frames");
        struct stat st {};
        if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size == 0)
          throw FileError("ffmpeg exited with status 0 but wrote nothing");
      },
      cancel);
}

}  // namespace rm::io
