// The MPI ranks of `stickslip sweep` (sweep_ranks.hpp).
#include "app/sweep_ranks.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#ifdef STICKSLIP_HAVE_MPI
// The C API only: OpenMPI would otherwise pull in its C++ bindings, which MPI::MPI_C does not link.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace stickslip::app {

#ifdef STICKSLIP_HAVE_MPI
namespace {

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

}  // namespace
#endif

SweepRanks::SweepRanks() {
#ifdef STICKSLIP_HAVE_MPI
  if (!launched_by_mpi()) return;
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized && MPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw std::runtime_error("MPI_Init failed");
  mpi_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE")) local_size_ = std::max(1, std::atoi(local));
#endif
}

SweepRanks::~SweepRanks() {
#ifdef STICKSLIP_HAVE_MPI
  if (mpi_) MPI_Finalize();
#endif
}

int SweepRanks::broadcast_from_root(int value) const {
#ifdef STICKSLIP_HAVE_MPI
  if (mpi_) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  return value;
}

std::vector<std::string> SweepRanks::gather_on_root(const std::string& mine) const {
  if (!mpi_) return {mine};
#ifdef STICKSLIP_HAVE_MPI
  const int length = static_cast<int>(mine.size());
  std::vector<int> lengths(root() ? size_ : 0), offsets(root() ? size_ : 0);
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  if (root()) {
    int total = 0;
    for (int r = 0; r < size_; ++r) {
      offsets[r] = total;
      total += lengths[r];
    }
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::string> parts;
  for (int r = 0; root() && r < size_; ++r) parts.push_back(all.substr(offsets[r], lengths[r]));
  return parts;
#else
  return {mine};
#endif
}

}  // namespace stickslip::app
