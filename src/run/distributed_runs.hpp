#pragma once
// The runs of a sweep (hugoniot speeds, ramp strain rates, poly seeds and orders, converge runs) spread over MPI ranks (ranks/ranks.hpp, docs/mpi.md) and,
// within a rank, over --jobs threads (parallel_runs.hpp). Rank r takes the runs i with i % ranks == r (neighbouring
// speeds cost about the same, so every rank gets a like share); each result travels to rank 0 as a cereal binary
// archive (Result needs a cereal serialize()), and rank 0 writes the sweep's output. A run's result does not depend on
// the rank or thread that ran it, so the output is the same for any number of ranks and jobs (tests/mpi).
//
// Errors: a failing run stops its own rank's sweep (no new run starts there; the other ranks finish their shares),
// and rank 0 rethrows the error of the lowest failing run with its type (InputError, SolverError, Interrupted, other
// std::exception as std::runtime_error): the same error for any number of ranks and jobs.
#include "core/error.hpp"
#include "ranks/ranks.hpp"
#include "run/parallel_runs.hpp"

#include <cereal/archives/binary.hpp>
#include <cereal/types/optional.hpp>
#include <cereal/types/string.hpp>
#include <cereal/types/vector.hpp>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace shockdem::run {

namespace detail {

// A run's failure as it crosses ranks: the run's index, which exception it was and its line.
struct RunFailure {
    enum Kind : std::uint8_t { None, Input, Solver, Interrupt, Other };
    std::uint64_t index = std::numeric_limits<std::uint64_t>::max();
    std::uint8_t kind = None;
    int signal_number = 0;
    std::string what;
    template <class Archive>
    void serialize(Archive& ar) { ar(index, kind, signal_number, what); }

    static RunFailure of(std::uint64_t index, std::exception_ptr e) {
        RunFailure f;
        f.index = index;
        try {
            std::rethrow_exception(e);
        } catch (const InputError& x) {
            f.kind = Input, f.what = x.what();
        } catch (const SolverError& x) {
            f.kind = Solver, f.what = x.what();
        } catch (const Interrupted& x) {
            f.kind = Interrupt, f.signal_number = x.signal_number, f.what = x.what();
        } catch (const std::exception& x) {
            f.kind = Other, f.what = x.what();
        } catch (...) {
            f.kind = Other, f.what = "a run failed with an exception that is not a std::exception";
        }
        return f;
    }
    [[noreturn]] void rethrow() const {
        switch (kind) {
        case Input: throw InputError(what);
        case Solver: throw SolverError(what);
        case Interrupt: throw Interrupted(signal_number, what);
        default: throw std::runtime_error(what);
        }
    }
};

} // namespace detail

// How many of n runs this rank takes (for its --jobs and --threads share).
inline std::size_t runs_of_this_rank(std::size_t n) {
    const std::size_t rank = static_cast<std::size_t>(ranks::rank()), size = static_cast<std::size_t>(ranks::size());
    return rank < n ? (n - rank + size - 1) / size : 0;
}

// " on rank r of n" under a launch of several ranks, else empty: for the progress lines of a rank's runs.
inline std::string rank_tag() {
    return ranks::distributed() ? " on rank " + std::to_string(ranks::rank()) + " of " + std::to_string(ranks::size()) : "";
}

// Calls body(i) for this rank's runs (i % ranks::size() == ranks::rank()) on `jobs` threads, body writing
// results[i]; then gathers every rank's results into `results` on rank 0. Returns true on rank 0 (results complete:
// write the output), false on the other ranks (their entries are partial: return without output). Collective: every
// rank calls it with the same n.
template <class Result>
bool for_each_run_over_ranks(std::size_t n, unsigned jobs, std::vector<Result>& results,
                             const std::function<void(std::size_t)>& body) {
    const std::size_t rank = static_cast<std::size_t>(ranks::rank()), size = static_cast<std::size_t>(ranks::size());
    if (size == 1) {
        for_each_in_parallel(n, jobs, body);
        return true;
    }
    std::vector<std::size_t> mine;
    for (std::size_t i = rank; i < n; i += size) mine.push_back(i);
    detail::RunFailure failure;
    std::vector<char> failed(mine.size(), 0);  // per run of this rank's share: its body threw
    try {
        for_each_in_parallel(mine.size(), jobs, [&](std::size_t k) {
            try {
                body(mine[k]);
            } catch (...) {
                failed[k] = 1;
                throw;
            }
        });
    } catch (...) {
        // for_each_in_parallel rethrows the error of the lowest failing index of this rank's share.
        std::size_t k = 0;
        while (k + 1 < failed.size() && !failed[k]) ++k;
        failure = detail::RunFailure::of(mine.empty() ? 0 : mine[k], std::current_exception());
    }
    // This rank's results as (index, result) after the failure, written in place (no copy of the results).
    std::ostringstream os(std::ios::binary);
    {
        cereal::BinaryOutputArchive ar(os);
        ar(failure, static_cast<std::uint64_t>(mine.size()));
        for (const std::size_t i : mine) ar(static_cast<std::uint64_t>(i), results[i]);
    }
    const std::vector<std::string> all = ranks::gather_to_root(os.str());
    if (rank != 0) return false;
    detail::RunFailure first;
    for (const std::string& bytes : all) {
        std::istringstream is(bytes, std::ios::binary);
        cereal::BinaryInputArchive ar(is);
        detail::RunFailure f;
        std::uint64_t count = 0;
        ar(f, count);
        for (std::uint64_t k = 0; k < count; ++k) {
            std::uint64_t i = 0;
            ar(i);
            ar(results.at(static_cast<std::size_t>(i)));
        }
        if (f.kind != detail::RunFailure::None && f.index < first.index) first = f;
    }
    if (first.kind != detail::RunFailure::None) first.rethrow();
    return true;
}

} // namespace shockdem::run
