#pragma once
// The process's place among MPI ranks (docs/mpi.md). The runs of a sweep (hugoniot, ramp, poly, converge) are spread over
// the ranks of an `mpirun` / `srun` launch; a process started any other way, or built without MPI
// (SHOCKDEM_MPI=OFF), is the one rank of a world of one and never touches MPI.
//
// The only home of MPI in shockdem: nothing else includes <mpi.h>. Physics modules know nothing of ranks.
#include <cstdint>
#include <string>
#include <vector>

namespace shockdem::ranks {

// Owns MPI for the life of main(): initialised when an MPI launcher started this process (its environment says so:
// OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_RANK), finalised by the destructor. One per process.
class Session {
public:
    Session(int& argc, char**& argv);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;
};

int rank();          // 0 .. size() - 1 (0 outside an MPI launch)
int size();          // ranks in the world (1 outside an MPI launch)
bool distributed();  // size() > 1
int ranks_on_this_node();  // ranks sharing this machine (1 outside an MPI launch): they share its cores
bool mpi_built();    // this binary was built with MPI
// The number of ranks the launcher started, from its environment (OMPI_COMM_WORLD_SIZE, PMI_SIZE; 1 when neither is
// set): a binary built without MPI tells from it that it was started as one of several ranks.
int launcher_size();

// Collective: the sum over every rank (modulo 2^64: exact, so the same whatever the order).
std::uint64_t sum_over_ranks(std::uint64_t mine);

// Ends every rank of the launch with this exit code (MPI_Abort): a rank that failed inside one decomposed simulation
// must not leave the others waiting in its next exchange. Outside a launch: std::exit.
[[noreturn]] void abort_all(int exit_code);

// Collective: rank 0's bytes to every rank (in pieces of at most 1 GiB).
void broadcast_from_root(std::string& bytes);

// Collective: every rank passes its bytes; rank 0 receives them all in rank order, the others an empty vector.
std::vector<std::string> gather_to_root(const std::string& mine);

} // namespace shockdem::ranks
