#pragma once
// The MPI world: when shaker is built with MPI and started by an MPI launcher (mpirun, mpiexec, srun), the
// ranks share out independent sweeps; otherwise there is one rank and nothing here touches MPI. MPI is
// initialised only under a launcher, so a plain `shaker ...` never pays for (or depends on) the MPI runtime.
// Only the main thread calls MPI, after the rank's worker threads have joined (MPI_THREAD_FUNNELED).
#include <functional>
#include <string>

namespace shaker::world {

void init(int& argc, char**& argv);
void finalize();
bool built_with_mpi();
// True when an MPI launcher started this process (its environment says so), with or without MPI built in.
bool launched_by_mpi();
// The number of ranks the launcher started (from its environment; 1 when not launched by one).
int launched_ranks();
int rank();
int size();
int local_size();  // ranks on this node: the cores are shared among them
void send(int destination, int tag, const std::string& bytes);
std::string receive(int source, int tag);
void barrier();
// Runs a command's checks (its input, its directory, its lock) on every rank and lets no rank start work
// unless every rank passed them: one rank refused alone (rank 0 finding a checkpoint that it had just written
// while rank 1 was slow to start) used to leave the others waiting for it forever. When some rank refused,
// each throws an InputError: its own, or rank 0 one that names the first refusing rank (which printed its
// own message).
void agree(const std::function<void()>& checks);
// Stops every rank (MPI_Abort) after one rank failed outside the independent units.
[[noreturn]] void abort(int status);

}  // namespace shaker::world
