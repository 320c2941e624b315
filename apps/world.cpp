#include "apps/world.hpp"

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <stdexcept>

#include "core/error.hpp"

#ifdef SHAKER_MPI
#include <mpi.h>
#endif

namespace shaker::world {

namespace {
#ifdef SHAKER_MPI
bool active = false;
#endif
int world_rank = 0, world_size = 1, node_size = 1;
}  // namespace

bool built_with_mpi() {
#ifdef SHAKER_MPI
  return true;
#else
  return false;
#endif
}

bool launched_by_mpi() {
  // Open MPI, MPICH/Hydra and Intel MPI, PMIx (srun --mpi=pmix), Slurm's PMI2.
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(name)) return true;
  return false;
}

int launched_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"})
    if (const char* v = std::getenv(name)) return std::max(1, std::atoi(v));
  return 1;
}

void init(int& argc, char**& argv) {
#ifdef SHAKER_MPI
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  active = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &world_size);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, world_rank, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &node_size);
  MPI_Comm_free(&node);
#else
  (void)argc, (void)argv;
#endif
}

void finalize() {
#ifdef SHAKER_MPI
  if (active) MPI_Finalize();
  active = false;
#endif
}

int rank() {
  return world_rank;
}
int size() {
  return world_size;
}
int local_size() {
  return node_size;
}

void send(int destination, int tag, const std::string& bytes) {
#ifdef SHAKER_MPI
  unsigned long long n = bytes.size();
  MPI_Send(&n, 1, MPI_UNSIGNED_LONG_LONG, destination, tag, MPI_COMM_WORLD);
  // In pieces: an MPI count is an int.
  for (size_t at = 0; at < bytes.size(); at += 1 << 30) {
    int piece = static_cast<int>(std::min<size_t>(bytes.size() - at, 1 << 30));
    MPI_Send(bytes.data() + at, piece, MPI_BYTE, destination, tag, MPI_COMM_WORLD);
  }
#else
  (void)destination, (void)tag, (void)bytes;
  throw std::logic_error("world::send without MPI");
#endif
}

std::string receive(int source, int tag) {
#ifdef SHAKER_MPI
  unsigned long long n = 0;
  MPI_Recv(&n, 1, MPI_UNSIGNED_LONG_LONG, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  std::string bytes(n, '\0');
  for (size_t at = 0; at < bytes.size(); at += 1 << 30) {
    int piece = static_cast<int>(std::min<size_t>(bytes.size() - at, 1 << 30));
    MPI_Recv(bytes.data() + at, piece, MPI_BYTE, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }
  return bytes;
#else
  (void)source, (void)tag;
  throw std::logic_error("world::receive without MPI");
#endif
}

void agree(const std::function<void()>& checks) {
  std::string refusal;
  try {
    checks();
  } catch (const InputError& e) {
    if (size() == 1) throw;
    refusal = e.what();
  }
#ifdef SHAKER_MPI
  if (!active) return;
  // The lowest refusing rank, or size() when none refused.
  int mine = refusal.empty() ? world_size : world_rank, first = world_size;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first == world_size) return;
  if (!refusal.empty() && world_rank != 0)
    std::cerr << "shaker (rank " << world_rank << "): " << refusal << "\n";
  if (!refusal.empty()) throw InputError(refusal);
  throw InputError("rank " + std::to_string(first) + " refused the command (its message above)");
#endif
}

void barrier() {
#ifdef SHAKER_MPI
  if (active) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

void abort(int status) {
#ifdef SHAKER_MPI
  if (active && world_size > 1) MPI_Abort(MPI_COMM_WORLD, status);
#endif
  std::exit(status);
}

}  // namespace shaker::world
