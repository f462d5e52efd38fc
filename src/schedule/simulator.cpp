#include "schedule/simulator.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace rm::schedule {

SimulationResult simulate(const std::vector<double>& costs, int workers, double overhead) {
  if (workers < 1)
    throw std::invalid_argument("simulate: workers must be at least 1 (got " +
                                std::to_string(workers) + ")");
  if (!std::isfinite(overhead) || overhead < 0.0)
    throw std::invalid_argument("simulate: overhead must be a finite number >= 0");

  SimulationResult r;
  const size_t n = costs.size();
  r.worker.resize(n);
  r.start.resize(n);
  r.end.resize(n);

  // Min-heap of (time the worker becomes free, worker index): ties go to the lowest index.
  using Slot = std::pair<double, int>;
  std::priority_queue<Slot, std::vector<Slot>, std::greater<Slot>> free;
  for (int w = 0; w < workers; ++w) free.emplace(0.0, w);

  for (size_t i = 0; i < n; ++i) {
    const double c = costs[i];
    if (!std::isfinite(c) || c < 0.0)
      throw std::invalid_argument("simulate: task " + std::to_string(i) +
                                  " has a negative or non-finite cost");
    auto [t, w] = free.top();
    free.pop();
    r.worker[i] = w;
    r.start[i] = t;
    r.end[i] = t + c + overhead;
    free.emplace(r.end[i], w);
    r.totalWork += c;
    if (r.end[i] > r.makespan) r.makespan = r.end[i];
  }
  r.ideal = r.totalWork / workers;
  // With nothing to do (makespan 0) no worker is ever idle: call that fully efficient.
  r.efficiency = r.makespan > 0.0 ? r.ideal / r.makespan : 1.0;
  return r;
}

SimulationResult simulateCluster(const std::vector<double>& costs, const std::vector<double>& bytes,
                                 int nodes, const NetworkModel& net, int inFlight) {
  if (nodes < 1) throw std::invalid_argument("simulateCluster: nodes must be at least 1");
  if (bytes.size() != costs.size())
    throw std::invalid_argument("simulateCluster: one byte count per task");
  if (!(net.bandwidth > 0.0) || net.latency < 0.0 || net.messageOverhead < 0.0 || inFlight < 1)
    throw std::invalid_argument("simulateCluster: a bandwidth > 0, latency and overhead >= 0");
  SimulationResult r;
  const size_t n = costs.size();
  r.worker.resize(n);
  r.start.resize(n);
  r.end.resize(n);
  // Rank 0 sends every node its first tasks, one message after another.
  using Slot = std::pair<double, int>;
  std::priority_queue<Slot, std::vector<Slot>, std::greater<Slot>> free;
  free.emplace(0.0, 0);
  for (int w = 1; w < nodes; ++w) free.emplace(net.latency + net.messageOverhead * inFlight * w, w);
  double link = 0.0;  // when rank 0's link is next free
  for (size_t i = 0; i < n; ++i) {
    const double c = costs[i];
    if (!std::isfinite(c) || c < 0.0 || !std::isfinite(bytes[i]) || bytes[i] < 0.0)
      throw std::invalid_argument("simulateCluster: task " + std::to_string(i) +
                                  " has a negative or non-finite cost or size");
    auto [t, w] = free.top();
    free.pop();
    const double done = t + c;
    double arrived = done;  // node 0 is rank 0: its results do not cross the network
    if (w != 0) {
      const double send = std::max(done + net.latency, link);
      link = send + net.messageOverhead + bytes[i] / net.bandwidth;
      arrived = link;
    }
    r.worker[i] = w;
    r.start[i] = t;
    r.end[i] = arrived;
    // The node goes on at once with a queued task; without one it waits for a new one to come.
    free.emplace(inFlight >= 2 || w == 0 ? done : arrived + net.messageOverhead + net.latency, w);
    r.totalWork += c;
    r.makespan = std::max(r.makespan, arrived);
  }
  r.ideal = r.totalWork / nodes;
  r.efficiency = r.makespan > 0.0 ? r.ideal / r.makespan : 1.0;
  return r;
}

}  // namespace rm::schedule
