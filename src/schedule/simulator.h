// Scheduling simulator: predicts the makespan of a task list on P workers that each take the next
// task in list order when they become free (list scheduling, as the CPU backend's queue and a GPU's
// stream of kernel launches do), with a fixed overhead per task (a kernel launch, a message round
// trip). Used to plan for machines far larger than the one measured.
#pragma once

#include <vector>

namespace rm::schedule {

struct SimulationResult {
  double makespan = 0.0;    // time until the last worker finishes
  double totalWork = 0.0;   // sum of task costs (without overheads)
  double ideal = 0.0;       // totalWork / workers
  double efficiency = 0.0;  // ideal / makespan
  std::vector<int> worker;  // which worker ran each task
  std::vector<double> start, end;
};

// costs: each task's cost in list order; overhead: added to every task.
SimulationResult simulate(const std::vector<double>& costs, int workers, double overhead = 0.0);

// A network between the nodes of a cluster and rank 0, which deals the tasks and receives every
// result (the gather is the bottleneck: results arrive over rank 0's one link, one at a time).
struct NetworkModel {
  double latency = 1.5e-6;        // seconds, one way, a small MPI message
  double bandwidth = 25e9;        // bytes a second into rank 0
  double messageOverhead = 1e-6;  // seconds of rank 0's time for each message it handles
};

// Master-worker list scheduling on `nodes` (node 0 is rank 0, which renders too and whose results
// stay local) with `inFlight` tasks queued at each node: a node takes the next task in list order
// when it becomes free; with inFlight >= 2 the next task is already there, with 1 it waits for its
// result to reach rank 0 and a task to come back. A result of bytes[i] leaves when its task ends,
// after `latency` takes rank 0's link for messageOverhead + bytes / bandwidth (results queue for
// the link), and the task counts as done when it has arrived. The makespan is the last arrival;
// efficiency is totalWork / nodes over it.
SimulationResult simulateCluster(const std::vector<double>& costs, const std::vector<double>& bytes,
                                 int nodes, const NetworkModel& network, int inFlight = 3);

}  // namespace rm::schedule
