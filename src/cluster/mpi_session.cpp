#include "cluster/mpi_session.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <list>
#include <mutex>
#include <thread>

namespace rm::cluster {
namespace {

MpiSession* g_session = nullptr;

std::string mpiMessage(int code) {
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(code, text, &len);
  return std::string(text, static_cast<size_t>(len));
}

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw ClusterError(std::string(what) + ": " + mpiMessage(code));
}

class MpiTransport : public Transport {
 public:
  MpiTransport() {
    check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
    char name[MPI_MAX_PROCESSOR_NAME] = {};
    int len = 0;
    check(MPI_Get_processor_name(name, &len), "MPI_Get_processor_name");
    std::vector<char> all(static_cast<size_t>(size_) * MPI_MAX_PROCESSOR_NAME);
    check(MPI_Allgather(name, MPI_MAX_PROCESSOR_NAME, MPI_CHAR, all.data(), MPI_MAX_PROCESSOR_NAME,
                        MPI_CHAR, MPI_COMM_WORLD),
          "MPI_Allgather");
    for (int r = 0; r < size_; ++r)
      hosts_.emplace_back(&all[static_cast<size_t>(r) * MPI_MAX_PROCESSOR_NAME]);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::string host(int r) const override {
    return r >= 0 && r < size_ ? hosts_[static_cast<size_t>(r)] : "?";
  }
  // Non-blocking: the data is copied and sent while the caller goes on (a worker renders its
  // next task while the last one's film travels); completed sends are reaped on every call, and
  // flush() waits for the rest.
  void send(int to, int tag, std::vector<uint8_t> data) override {
    std::lock_guard<std::mutex> lock(sendMutex_);
    reap();
    const size_t bytes = data.size();
    pending_.push_back({MPI_REQUEST_NULL, std::move(data), to});
    Pending& p = pending_.back();
    check(MPI_Isend(p.data.data(), static_cast<int>(p.data.size()), MPI_BYTE, to, tag,
                    MPI_COMM_WORLD, &p.request),
          ("sending to rank " + std::to_string(to) + " on " + host(to)).c_str());
    bytesSent += bytes;
    ++messagesSent;
  }
  // Waits for the pending sends, at most `limit` seconds (a rank that stopped early never takes
  // its last messages); what is left is cancelled.
  void flush(double limit = 5.0) {
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(limit));
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(sendMutex_);
        reap();
        if (pending_.empty()) return;
        if (std::chrono::steady_clock::now() >= until) {
          for (Pending& p : pending_) {
            MPI_Cancel(&p.request);
            MPI_Request_free(&p.request);
          }
          pending_.clear();
          return;
        }
      }
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  }
  ~MpiTransport() override {
    try {
      flush();
    } catch (...) {
    }
  }
  std::optional<Message> receive(const std::vector<int>& tags, double timeout) override {
    {
      std::lock_guard<std::mutex> lock(sendMutex_);
      reap();
    }
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(timeout));
    int wait = 20;
    for (;;) {
      for (int tag : tags) {
        int flag = 0;
        MPI_Message msg;
        MPI_Status status;
        check(MPI_Improbe(MPI_ANY_SOURCE, tag, MPI_COMM_WORLD, &flag, &msg, &status),
              "MPI_Improbe");
        if (!flag) continue;
        int count = 0;
        check(MPI_Get_count(&status, MPI_BYTE, &count), "MPI_Get_count");
        Message m;
        m.source = status.MPI_SOURCE;
        m.tag = status.MPI_TAG;
        m.data.resize(static_cast<size_t>(count));
        check(MPI_Mrecv(m.data.data(), count, MPI_BYTE, &msg, MPI_STATUS_IGNORE), "MPI_Mrecv");
        bytesReceived += m.data.size();
        ++messagesReceived;
        return m;
      }
      if (std::chrono::steady_clock::now() >= until) return std::nullopt;
      // Polling backs off from 20 us to 1 ms while nothing comes, so that a waiting queue thread
      // costs the rank's renderer next to nothing (with tasks in flight, latency is hidden).
      std::this_thread::sleep_for(std::chrono::microseconds(wait));
      wait = std::min(wait * 2, 1000);
    }
  }

 private:
  struct Pending {
    MPI_Request request;
    std::vector<uint8_t> data;
    int to;
  };
  // Drops the sends that completed (sendMutex_ held).
  void reap() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      check(MPI_Test(&it->request, &done, MPI_STATUS_IGNORE),
            ("sending to rank " + std::to_string(it->to) + " on " + host(it->to)).c_str());
      it = done ? pending_.erase(it) : std::next(it);
    }
  }

  int rank_ = 0, size_ = 1;
  std::vector<std::string> hosts_;
  std::mutex sendMutex_;
  std::list<Pending> pending_;  // stable addresses: MPI holds the buffers
};

bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

}  // namespace

bool mpiBuilt() { return true; }
MpiSession* currentMpiSession() { return g_session; }

std::unique_ptr<MpiSession> MpiSession::startIfLaunched(int& argc, char**& argv) {
  if (!launchedByMpi()) return nullptr;
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &provided), "MPI_Init_thread");
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  if (provided < MPI_THREAD_MULTIPLE) {
    MPI_Finalize();
    throw ClusterError(
        "the MPI library does not support MPI_THREAD_MULTIPLE, which raymarch's queue thread "
        "needs (OpenMPI and MPICH builds from Debian do)");
  }
  std::unique_ptr<MpiSession> s(new MpiSession());
  g_session = s.get();
  return s;
}

MpiSession::MpiSession() : transport_(std::make_unique<MpiTransport>()) {}

MpiSession::~MpiSession() {
  g_session = nullptr;
  transport_.reset();
  MPI_Finalize();
}

void MpiSession::abort(int status) {
  MPI_Abort(MPI_COMM_WORLD, status);
  std::_Exit(status);
}

}  // namespace rm::cluster
