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
  if (!findFfmpeg())
    throw FileError("--video " + path +
                    ": videos are encoded by ffmpeg, which is not installed (on Debian: "
                    "sudo apt-get install ffmpeg); the frames alone can be rendered without "
                    "--video");
  checkWritable(path);
}

void writeVideo(const std::string& path, const std::vector<std::string>& frames, double rate,
                const std::atomic<bool>* cancel) {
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
        int in[2];
        if (::pipe(in) != 0) throw FileError(std::string("pipe: ") + std::strerror(errno));
        FILE* err = std::tmpfile();
        const pid_t pid = ::fork();
        if (pid < 0) throw FileError(std::string("cannot start ffmpeg: ") + std::strerror(errno));
        if (pid == 0) {
          ::dup2(in[0], 0);
          if (err) ::dup2(::fileno(err), 2);
          const int devnull = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
          if (devnull >= 0) ::dup2(devnull, 1);
          // The output as fd 3 without close-on-exec (dup2 onto itself would keep the flag).
          if (fd == 3) {
            ::fcntl(3, F_SETFD, 0);
          } else {
            ::dup2(fd, 3);
          }
          ::close(in[0]);
          ::close(in[1]);
          std::vector<char*> argv;
          for (std::string& a : args) argv.push_back(a.data());
          argv.push_back(nullptr);
          ::execv(argv[0], argv.data());
          _exit(127);
        }
        ::close(in[0]);
        // ffmpeg stopping early closes the pipe: a write error, not a signal.
        struct sigaction ignore {
        }, old{};
        ignore.sa_handler = SIG_IGN;
        ::sigaction(SIGPIPE, &ignore, &old);
        bool interrupted = false, pipeClosed = false;
        std::vector<char> buf(1 << 16);
        for (const std::string& f : frames) {
          if (cancel && cancel->load()) {
            interrupted = true;
            break;
          }
          const int src = ::open(f.c_str(), O_RDONLY | O_CLOEXEC);
          if (src < 0) {
            ::close(in[1]);
            ::kill(pid, SIGTERM);
            ::waitpid(pid, nullptr, 0);
            ::sigaction(SIGPIPE, &old, nullptr);
            throw FileError("cannot read the frame '" + f + "': " + std::strerror(errno));
          }
          ssize_t n;
          while (!pipeClosed && (n = ::read(src, buf.data(), buf.size())) > 0) {
            ssize_t off = 0;
            while (off < n) {
              const ssize_t w = ::write(in[1], buf.data() + off, static_cast<size_t>(n - off));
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
        }
        ::close(in[1]);
        if (interrupted) ::kill(pid, SIGTERM);
        int status = 0;
        while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        ::sigaction(SIGPIPE, &old, nullptr);
        std::string message;
        if (err) {
          std::rewind(err);
          char line[512];
          while (std::fgets(line, sizeof line, err)) message += line;
          std::fclose(err);
        }
        if (interrupted || (cancel && cancel->load())) throw Interrupted();
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
          while (!message.empty() && std::isspace(static_cast<unsigned char>(message.back())))
            message.pop_back();
          throw FileError("ffmpeg failed" +
                          (message.empty() ? std::string() : ": " + message.substr(0, 800)));
        }
      },
      cancel);
}

}  // namespace rm::io
