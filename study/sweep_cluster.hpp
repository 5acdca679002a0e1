// The processes that share one sweep: this process alone (its threads), or the ranks of an MPI
// job. Work is handed out through one global counter (next pending point), so fast ranks take
// more points; results never travel through MPI, they go to each rank's journal file.
#pragma once

#include <atomic>
#include <memory>
#include <string>

namespace shoal {

struct SweepTally {
    long done = 0;      // points finished by every process so far
    long failures = 0;  // of which diverged or invalid
};

class SweepCluster {
  public:
    virtual ~SweepCluster() = default;
    virtual int rank() const = 0;
    virtual int size() const = 0;
    virtual void barrier() = 0;
    virtual long take() = 0;                        // 0, 1, 2, ... across all processes
    virtual SweepTally finished(bool failure) = 0;  // counts one point, returns the totals
    virtual std::string writer() const = 0;         // journal name: "main", "rank-3"
};

// One process: its threads share the counter.
class LocalCluster final : public SweepCluster {
  public:
    int rank() const override { return 0; }
    int size() const override { return 1; }
    void barrier() override {}
    long take() override { return next_++; }
    SweepTally finished(bool failure) override {
        const long f = failure ? ++failures_ : failures_.load();
        return {++done_, f};
    }
    std::string writer() const override { return "main"; }

  private:
    std::atomic<long> next_{0}, done_{0}, failures_{0};
};

// MPI_Init on the first call; every rank of `mpirun -np K shoal sweep ... --mpi` calls it.
// Throws std::runtime_error when shoal was built without MPI (CMake found no OpenMPI).
std::unique_ptr<SweepCluster> make_mpi_cluster();
bool built_with_mpi();
// Ends the whole MPI job (a refusal seen by one rank must not leave the others waiting).
[[noreturn]] void abort_mpi_job(int code);

}  // namespace shoal
