#pragma once
// Compact length-2 N_Vectors for one CVODE element solver (docs/model.md §4, "memory").
//
// Why: SUNDIALS' serial vector costs four heap blocks per vector (header, a private copy of the ~60-pointer ops
// table, content, data), and CVODE clones ~20 of them per solver: that was ~12 of the 14.5 KB per live solver,
// scattered over the heap, and with thousands of live solvers every internal step missed the cache on them.
// Here every vector of one solver lives in one contiguous arena (header, content and data in one 80-byte slot)
// and all vectors share one ops table. The content starts with SUNDIALS' own serial content struct and the ops
// are the serial ones (only clone/destroy differ), so the arithmetic is exactly the serial vector's,
// NV_Ith_S works and the dense linear solver accepts it (it reports SUNDIALS_NVEC_SERIAL).
#include <cstddef>
#include <memory>
#include <sundials/sundials_nvector.h>

namespace shockdem::kinetics {

class CompactVectorArena {
public:
    // slots: vectors held in the arena; clones beyond it fall back to one heap block each (counted).
    CompactVectorArena(SUNContext ctx, std::size_t slots);
    ~CompactVectorArena();
    CompactVectorArena(const CompactVectorArena&) = delete;
    CompactVectorArena& operator=(const CompactVectorArena&) = delete;

    // A new length-2 vector (zeroed) in this arena; clones of it (CVODE's work vectors) land here too.
    // The arena must outlive every vector made from it; N_VDestroy on an arena vector is a no-op.
    N_Vector make();
    std::size_t slots_used() const { return used_; }
    std::size_t heap_fallbacks() const { return heap_; }
    // Start of the slot block (the solver's prefetch range includes it).
    const void* data() const { return slots_.get(); }
    static constexpr sunindextype kLength = 2;

    struct Slot;  // public only for the clone/destroy callbacks

private:
    friend struct CompactVectorOps;
    N_Vector take(SUNContext ctx);

    SUNContext ctx_;
    std::unique_ptr<Slot[]> slots_;
    std::size_t capacity_, used_ = 0, heap_ = 0;
};

} // namespace shockdem::kinetics
