// The MPI work counter: rank 0 exposes three longs (next point, done, failures) in an RMA window
// and every rank updates them with MPI_Fetch_and_op under a passive-target lock, so no rank
// waits for a coordinator and rank 0 runs points like the others. Built only where CMake finds
// MPI (SHOAL_HAVE_MPI); otherwise --mpi is refused with the reason.
#include <stdexcept>

#include "study/sweep_cluster.hpp"

#ifdef SHOAL_HAVE_MPI
#include <mpi.h>

#include <cstdlib>
#include <mutex>

namespace shoal {

namespace {

class MpiCluster final : public SweepCluster {
  public:
    MpiCluster() {
        int initialized = 0;
        MPI_Initialized(&initialized);
        if (!initialized) {
            int provided = 0;
            // Worker threads of one rank call in turn (the mutex below): SERIALIZED is enough.
            MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
            std::atexit([] {
                int finalized = 0;
                MPI_Finalized(&finalized);
                if (!finalized) MPI_Finalize();
            });
        }
        MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
        MPI_Comm_size(MPI_COMM_WORLD, &size_);
        MPI_Win_allocate(rank_ == 0 ? 3 * sizeof(long) : 0, sizeof(long), MPI_INFO_NULL,
                         MPI_COMM_WORLD, &base_, &win_);
        if (rank_ == 0) {
            MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win_);
            base_[0] = base_[1] = base_[2] = 0;
            MPI_Win_unlock(0, win_);
        }
        MPI_Barrier(MPI_COMM_WORLD);
    }
    ~MpiCluster() override { MPI_Win_free(&win_); }
    int rank() const override { return rank_; }
    int size() const override { return size_; }
    void barrier() override {
        const std::lock_guard<std::mutex> lock(mutex_);
        MPI_Barrier(MPI_COMM_WORLD);
    }
    long take() override { return add(0, 1); }
    SweepTally finished(bool failure) override {
        const std::lock_guard<std::mutex> lock(mutex_);
        long one = 1, f = failure ? 1 : 0, done = 0, failures = 0;
        MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, win_);
        MPI_Fetch_and_op(&one, &done, MPI_LONG, 0, 1, MPI_SUM, win_);
        MPI_Fetch_and_op(&f, &failures, MPI_LONG, 0, 2, MPI_SUM, win_);
        MPI_Win_unlock(0, win_);
        return {done + 1, failures + f};
    }
    std::string writer() const override { return "rank-" + std::to_string(rank_); }

  private:
    long add(int slot, long value) {
        const std::lock_guard<std::mutex> lock(mutex_);
        long old = 0;
        MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, win_);
        MPI_Fetch_and_op(&value, &old, MPI_LONG, 0, slot, MPI_SUM, win_);
        MPI_Win_unlock(0, win_);
        return old;
    }
    int rank_ = 0, size_ = 1;
    long* base_ = nullptr;
    MPI_Win win_{};
    std::mutex mutex_;
};

}  // namespace

std::unique_ptr<SweepCluster> make_mpi_cluster() {
    return std::make_unique<MpiCluster>();
}
bool built_with_mpi() {
    return true;
}
void abort_mpi_job(int code) {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::exit(code);
}

}  // namespace shoal

#else

#include <cstdlib>

namespace shoal {

std::unique_ptr<SweepCluster> make_mpi_cluster() {
    throw std::runtime_error(
        "--mpi: shoal was built without MPI (CMake found no OpenMPI; install libopenmpi-dev and "
        "openmpi-bin, "
        "or use --shard I/K with a batch scheduler, docs/sweeps.md)");
}
bool built_with_mpi() {
    return false;
}
void abort_mpi_job(int code) {
    std::exit(code);
}

}  // namespace shoal

#endif
