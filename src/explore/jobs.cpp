#include "explore/jobs.h"

#include "explore/guard.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace rm::explore {

using nlohmann::json;

Jobs::~Jobs() {
  cancelAll();
  for (auto& [id, job] : jobs_)
    if (job->watcher.joinable()) job->watcher.join();
}

std::string Jobs::start(const JobSpec& spec) {
  std::vector<std::string> args = {program_,    "render",     spec.scene, "-o",
                                   spec.output, "--progress", "json"};
  if (spec.kind == "sequence") {
    args.insert(args.end(), {"--frames", "all", "--overwrite"});
  }
  args.insert(args.end(), spec.args.begin(), spec.args.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int pipeFds[2];
  if (pipe2(pipeFds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("cannot start the render: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipeFds[1], STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, program_.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipeFds[1]);
  if (rc != 0) {
    close(pipeFds[0]);
    throw std::runtime_error(std::string("cannot start the render: ") + std::strerror(rc));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string id = std::to_string(next_++);
  auto job = std::make_unique<Job>();
  job->spec = spec;
  job->pid = pid;
  Job& j = *job;
  jobs_[id] = std::move(job);
  j.watcher = std::thread([this, &j, fd = pipeFds[0]] { watch(j, fd); });
  return id;
}

// Reads the render's progress lines ({"fraction": ..., "frames_done": ..., "frames": ...}) and
// its last message, then its exit status.
void Jobs::watch(Job& job, int errFd) {
  std::string pending, lastMessage;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(errFd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    pending.append(buf, static_cast<size_t>(n));
    size_t nl;
    while ((nl = pending.find('\n')) != std::string::npos) {
      const std::string line = pending.substr(0, nl);
      pending.erase(0, nl + 1);
      const json j = json::parse(line, nullptr, false);
      if (j.is_object() && j.contains("fraction") && j["fraction"].is_number()) {
        double f = j["fraction"].get<double>();
        if (j.contains("frames") && j["frames"].is_number() && j["frames"].get<double>() > 0)
          f = (j.value("frames_done", 0.0) + f) / j["frames"].get<double>();
        std::lock_guard<std::mutex> lock(mutex_);
        job.progress = f;
      } else if (!line.empty()) {
        lastMessage = line.rfind("raymarch: ", 0) == 0 ? line.substr(10) : line;
      }
    }
  }
  close(errFd);
  // Waited for without reaping it, so that its id stays its own until it is marked finished
  // (cancel() signals it only while it is running).
  siginfo_t info{};
  while (waitid(P_PID, job.pid, &info, WEXITED | WNOWAIT) < 0 && errno == EINTR) {
  }
  std::lock_guard<std::mutex> lock(mutex_);
  int status = 0;
  while (waitpid(job.pid, &status, 0) < 0 && errno == EINTR) {
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  job.state = ok ? "done" : job.cancelled ? "cancelled" : "failed";
  if (ok) job.progress = 1.0;
  job.message = lastMessage;
  job.pid = -1;
}

json Jobs::infoLocked(const std::string& id, const Job& job) const {
  return {{"id", id},
          {"kind", job.spec.kind},
          {"state", job.state},
          {"progress", job.progress},
          {"message", job.message},
          {"outputs", job.state == "done" ? json(job.spec.outputs) : json::array()}};
}

Jobs::Job& Jobs::find(const std::string& id) {
  auto it = jobs_.find(id);
  if (it == jobs_.end()) throw BadRequest(404, "there is no render job " + id);
  return *it->second;
}

json Jobs::info(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  return infoLocked(id, find(id));
}

json Jobs::list() {
  std::lock_guard<std::mutex> lock(mutex_);
  json out = json::array();
  for (const auto& [id, job] : jobs_) out.push_back(infoLocked(id, *job));
  return {{"jobs", out}};
}

json Jobs::cancel(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  Job& job = find(id);
  if (job.pid > 0) {
    job.cancelled = true;
    kill(job.pid, SIGINT);  // the command line stops and writes nothing half-finished
  }
  return infoLocked(id, job);
}

int Jobs::running() {
  std::lock_guard<std::mutex> lock(mutex_);
  int n = 0;
  for (const auto& [id, job] : jobs_) n += job->pid > 0;
  return n;
}

void Jobs::cancelAll() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [id, job] : jobs_)
    if (job->pid > 0) {
      job->cancelled = true;
      kill(job->pid, SIGINT);
    }
}

}  // namespace rm::explore
