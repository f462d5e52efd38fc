// The explorer's background renders: final stills and frame sequences of a saved scene, each
// run as the command line itself (`raymarch render FILE -o OUT --progress json`, a child
// process of the same program), so that what the explorer renders is, byte for byte, what the
// command line renders from the saved file, written atomically by the same code; a job is
// cancelled as the command line is interrupted (SIGINT: nothing half-written is left).
#pragma once

#include <sys/types.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace rm::explore {

struct JobSpec {
  std::string kind;                  // "still" or "sequence"
  std::string scene;                 // the saved scene file (absolute)
  std::string output;                // the image, or the frames' pattern (absolute)
  std::vector<std::string> outputs;  // what to offer for download (relative to the root)
  std::vector<std::string> args;     // more arguments for `raymarch render`
};

class Jobs {
 public:
  explicit Jobs(std::string program) : program_(std::move(program)) {}
  ~Jobs();  // cancels the jobs still running and waits for them

  std::string start(const JobSpec& spec);
  nlohmann::json info(const std::string& id);  // throws BadRequest (404) for an unknown job
  nlohmann::json list();
  nlohmann::json cancel(const std::string& id);
  void cancelAll();
  int running();  // jobs not finished

 private:
  struct Job {
    JobSpec spec;
    pid_t pid = -1;
    std::string state = "running", message;
    double progress = 0.0;
    bool cancelled = false;
    std::thread watcher;
  };
  void watch(Job& job, int errFd);
  Job& find(const std::string& id);  // under the lock
  nlohmann::json infoLocked(const std::string& id, const Job& job) const;

  std::string program_;
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Job>> jobs_;
  int next_ = 1;
};

}  // namespace rm::explore
