#pragma once
// The MPI ranks of `stickslip sweep`. MPI is started only when the process was launched by an MPI
// launcher (mpirun sets OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK) and only by the sweep: a plain
// run neither needs mpirun nor pays MPI's start-up. Without MPI (not launched, or built without
// it) there is one rank and every call below is local.
#include <string>
#include <vector>

namespace stickslip::app {

class SweepRanks {
 public:
  SweepRanks();   // MPI_Init when launched by mpirun
  ~SweepRanks();  // MPI_Finalize
  SweepRanks(const SweepRanks&) = delete;
  SweepRanks& operator=(const SweepRanks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  // Ranks on this machine (OMPI_COMM_WORLD_LOCAL_SIZE), to share its cores between them.
  int local_size() const { return local_size_; }
  // Rank 0's `value` on every rank (a collective: every rank must call it).
  int broadcast_from_root(int value) const;
  // Every rank's `mine`, in rank order, on rank 0; empty on the other ranks (collective).
  std::vector<std::string> gather_on_root(const std::string& mine) const;

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
  bool mpi_ = false;
};

}  // namespace stickslip::app
