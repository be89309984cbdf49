#include "ranks/ranks.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#ifdef SHOCKDEM_HAVE_MPI
#include <mpi.h>
#endif

namespace shockdem::ranks {
namespace {

int world_rank = 0, world_size = 1, local_size = 1;

#ifdef SHOCKDEM_HAVE_MPI
bool initialised = false;

// Set by Open MPI's mpirun, by PMI-1/2 launchers (MPICH's hydra, Slurm's srun --mpi=pmi2) and by PMIx ones (srun
// --mpi=pmix): a process started by none of them is not part of a launch.
bool launched_by_mpi() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
        if (std::getenv(v) != nullptr) return true;
    return false;
}

void check(int rc, const char* what) {
    if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}
#endif

} // namespace

Session::Session([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
#ifdef SHOCKDEM_HAVE_MPI
    if (!launched_by_mpi()) return;
    // Only the main thread calls MPI (the runs' threads never do).
    int provided = 0;
    check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    initialised = true;
    check(MPI_Comm_rank(MPI_COMM_WORLD, &world_rank), "MPI_Comm_rank");
    check(MPI_Comm_size(MPI_COMM_WORLD, &world_size), "MPI_Comm_size");
    MPI_Comm node;
    check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, world_rank, MPI_INFO_NULL, &node),
          "MPI_Comm_split_type");
    check(MPI_Comm_size(node, &local_size), "MPI_Comm_size");
    MPI_Comm_free(&node);
#endif
}

Session::~Session() {
#ifdef SHOCKDEM_HAVE_MPI
    if (initialised) MPI_Finalize();
#endif
}

int launcher_size() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
        if (const char* n = std::getenv(v)) return std::max(1, std::atoi(n));
    return 1;
}

int rank() { return world_rank; }
int size() { return world_size; }
bool distributed() { return world_size > 1; }
int ranks_on_this_node() { return local_size; }
bool mpi_built() {
#ifdef SHOCKDEM_HAVE_MPI
    return true;
#else
    return false;
#endif
}

void abort_all(int exit_code) {
#ifdef SHOCKDEM_HAVE_MPI
    if (distributed()) MPI_Abort(MPI_COMM_WORLD, exit_code);
#endif
    std::exit(exit_code);
}

std::uint64_t sum_over_ranks(std::uint64_t mine) {
    if (!distributed()) return mine;
#ifdef SHOCKDEM_HAVE_MPI
    unsigned long long v = mine, sum = 0;
    check(MPI_Allreduce(&v, &sum, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce");
    return sum;
#else
    return mine;
#endif
}

void broadcast_from_root([[maybe_unused]] std::string& bytes) {
    if (!distributed()) return;
#ifdef SHOCKDEM_HAVE_MPI
    unsigned long long n = bytes.size();
    check(MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
    bytes.resize(n);
    constexpr unsigned long long kPiece = 1ull << 30;
    for (unsigned long long at = 0; at < n; at += kPiece) {
        const int count = static_cast<int>(std::min<unsigned long long>(kPiece, n - at));
        check(MPI_Bcast(bytes.data() + at, count, MPI_BYTE, 0, MPI_COMM_WORLD), "MPI_Bcast");
    }
#endif
}

std::vector<std::string> gather_to_root(const std::string& mine) {
    if (!distributed()) return {mine};
#ifdef SHOCKDEM_HAVE_MPI
    const unsigned long long n = mine.size();
    std::vector<unsigned long long> sizes(world_rank == 0 ? static_cast<std::size_t>(world_size) : 0);
    check(MPI_Gather(&n, 1, MPI_UNSIGNED_LONG_LONG, sizes.data(), 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD),
          "MPI_Gather");
    // Point to point, one message per rank: a rank's results may pass the 2 GiB an int count of MPI_Gatherv holds
    // (profiles of every snapshot), so each is sent in pieces of at most 1 GiB.
    constexpr unsigned long long kPiece = 1ull << 30;
    std::vector<std::string> all;
    if (world_rank == 0) {
        all.resize(static_cast<std::size_t>(world_size));
        all[0] = mine;
        for (int r = 1; r < world_size; ++r) {
            std::string& s = all[static_cast<std::size_t>(r)];
            s.resize(sizes[static_cast<std::size_t>(r)]);
            for (unsigned long long at = 0; at < s.size(); at += kPiece) {
                const int count = static_cast<int>(std::min<unsigned long long>(kPiece, s.size() - at));
                check(MPI_Recv(s.data() + at, count, MPI_BYTE, r, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
            }
        }
    } else {
        for (unsigned long long at = 0; at < n; at += kPiece) {
            const int count = static_cast<int>(std::min<unsigned long long>(kPiece, n - at));
            check(MPI_Send(mine.data() + at, count, MPI_BYTE, 0, 0, MPI_COMM_WORLD), "MPI_Send");
        }
    }
    return all;
#else
    return {mine};
#endif
}

} // namespace shockdem::ranks
