// The build without MPI: no session, ever.
#include "cluster/mpi_session.h"

#include <cstdlib>

namespace rm::cluster {

bool mpiBuilt() { return false; }
MpiSession* currentMpiSession() { return nullptr; }
std::unique_ptr<MpiSession> MpiSession::startIfLaunched(int&, char**&) { return nullptr; }
MpiSession::~MpiSession() = default;
void MpiSession::abort(int status) { std::_Exit(status); }
MpiSession::MpiSession() = default;

}  // namespace rm::cluster
