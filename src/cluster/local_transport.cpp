#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>

#include "cluster/transport.h"

namespace rm::cluster {
namespace {

struct Mailbox {
  std::mutex mutex;
  std::condition_variable arrived;
  std::deque<Message> messages;
};

class LocalTransport : public Transport {
 public:
  LocalTransport(int rank, std::vector<std::shared_ptr<Mailbox>> boxes)
      : rank_(rank), boxes_(std::move(boxes)) {}
  int rank() const override { return rank_; }
  int size() const override { return static_cast<int>(boxes_.size()); }
  std::string host(int rank) const override { return "local-" + std::to_string(rank); }
  void send(int to, int tag, std::vector<uint8_t> data) override {
    if (to < 0 || to >= size())
      throw ClusterError("send to rank " + std::to_string(to) + ": no such rank");
    Mailbox& box = *boxes_[static_cast<size_t>(to)];
    {
      std::lock_guard<std::mutex> lock(box.mutex);
      bytesSent += data.size();
      box.messages.push_back({rank_, tag, std::move(data)});
    }
    box.arrived.notify_all();
    ++messagesSent;
  }
  std::optional<Message> receive(const std::vector<int>& tags, double timeout) override {
    Mailbox& box = *boxes_[static_cast<size_t>(rank_)];
    std::unique_lock<std::mutex> lock(box.mutex);
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(timeout));
    for (;;) {
      auto it = std::find_if(box.messages.begin(), box.messages.end(), [&](const Message& m) {
        return std::find(tags.begin(), tags.end(), m.tag) != tags.end();
      });
      if (it != box.messages.end()) {
        Message m = std::move(*it);
        box.messages.erase(it);
        bytesReceived += m.data.size();
        ++messagesReceived;
        return m;
      }
      if (box.arrived.wait_until(lock, until) == std::cv_status::timeout) return std::nullopt;
    }
  }

 private:
  int rank_;
  std::vector<std::shared_ptr<Mailbox>> boxes_;
};

}  // namespace

std::vector<std::unique_ptr<Transport>> localCluster(int size) {
  std::vector<std::shared_ptr<Mailbox>> boxes;
  for (int i = 0; i < size; ++i) boxes.push_back(std::make_shared<Mailbox>());
  std::vector<std::unique_ptr<Transport>> out;
  for (int i = 0; i < size; ++i) out.push_back(std::make_unique<LocalTransport>(i, boxes));
  return out;
}

}  // namespace rm::cluster
