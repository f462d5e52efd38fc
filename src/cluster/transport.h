// How ranks of a cluster render exchange messages: a small interface with an MPI implementation
// (mpi_transport.cpp, built when MPI is found) and an in-process one (threads in one process) for
// tests. Messages are byte vectors with a tag; a receive asks for some tags and waits at most a
// given time, so a rank that stops answering is noticed instead of waited for.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace rm::cluster {

// A failure of the cluster: a rank that died or stopped answering, a malformed message, an MPI
// error. The message names the rank and its host.
class ClusterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Message {
  int source = -1;
  int tag = 0;
  std::vector<uint8_t> data;
};

class Transport {
 public:
  virtual ~Transport() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // The host a rank runs on, for messages and statistics.
  virtual std::string host(int rank) const = 0;
  // Sends data to rank `to` (this rank too). It may return before the data has left: the transport
  // owns the bytes (move them in to save a copy).
  virtual void send(int to, int tag, std::vector<uint8_t> data) = 0;
  // The next message carrying one of `tags`, from any rank, waiting at most timeoutSeconds;
  // nullopt when none came. Threads may receive at once if they ask for different tags.
  virtual std::optional<Message> receive(const std::vector<int>& tags, double timeoutSeconds) = 0;

  // Traffic of this rank, for the statistics.
  std::atomic<uint64_t> bytesSent{0}, messagesSent{0}, bytesReceived{0}, messagesReceived{0};

  // Whether asset `id` still has to go to rank `to` (true once per pair): rank 0 sends a scene's
  // texels to each rank once, with the first job or frame that needs them.
  bool firstSend(int to, uint64_t id) {
    std::lock_guard<std::mutex> lock(assetsMutex_);
    return assetsSent_.insert({to, id}).second;
  }

 private:
  std::mutex assetsMutex_;
  std::set<std::pair<int, uint64_t>> assetsSent_;
};

// `size` ranks in one process (threads), connected to each other.
std::vector<std::unique_ptr<Transport>> localCluster(int size);

}  // namespace rm::cluster
