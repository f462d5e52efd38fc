// MPI for the command line: initialised when the program was started by mpirun (or srun), with
// MPI_THREAD_MULTIPLE (rank 0's queue thread and its worker both communicate), errors returned
// rather than aborting, and finalised at exit. Without an MPI build, or outside mpirun, there is
// no session and every render is a single process.
#pragma once

#include <memory>
#include <string>

#include "cluster/transport.h"

namespace rm::cluster {

class MpiSession {
 public:
  // The session when this process was launched by an MPI launcher and MPI is built in; nullptr
  // otherwise. Throws ClusterError when MPI cannot start as needed.
  static std::unique_ptr<MpiSession> startIfLaunched(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  Transport& transport() { return *transport_; }
  int rank() const { return transport_->rank(); }
  int size() const { return transport_->size(); }
  // Ends the job from any rank, when one rank cannot go on (the others are stopped too).
  [[noreturn]] void abort(int status);

 private:
  MpiSession();
  std::unique_ptr<Transport> transport_;
};

// Whether this build has MPI (-DRAYMARCH_MPI).
bool mpiBuilt();

// The session the command line started (nullptr: none), for the render command.
MpiSession* currentMpiSession();

}  // namespace rm::cluster
