#include "kinetics/compact_nvector.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <nvector/nvector_serial.h>
#include <type_traits>

namespace shockdem::kinetics {

// Content: SUNDIALS' serial content first (the serial ops and NV_*_S macros read only that), then the owner.
struct CompactContent {
    _N_VectorContent_Serial serial;
    CompactVectorArena* arena;
    bool heap;  // a fallback block of its own (freed by destroy), not an arena slot
};
struct CompactVectorArena::Slot {
    _generic_N_Vector v;  // first member: an N_Vector is a pointer to its slot
    CompactContent c;
    double data[CompactVectorArena::kLength];
};
static_assert(std::is_standard_layout_v<CompactContent> && offsetof(CompactContent, serial) == 0);
static_assert(std::is_standard_layout_v<CompactVectorArena::Slot> && offsetof(CompactVectorArena::Slot, v) == 0);

namespace {

// Length-2 arithmetic (the element ODE's size), written out so each operation is a few instructions instead of
// the serial vector's general loop with its special cases (profiled: ~40 % of CVODE's work at N = 2 was vector
// operations). The fused operations are provided so CVODE's predictor/corrector updates are one call each.
constexpr int kN = CompactVectorArena::kLength;
inline double* D(N_Vector v) { return static_cast<_N_VectorContent_Serial*>(v->content)->data; }

void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
    const double *xd = D(x), *yd = D(y);
    double* zd = D(z);
    for (int i = 0; i < kN; ++i) zd[i] = a * xd[i] + b * yd[i];
}
void constant(realtype c, N_Vector z) {
    for (int i = 0; i < kN; ++i) D(z)[i] = c;
}
void prod(N_Vector x, N_Vector y, N_Vector z) {
    for (int i = 0; i < kN; ++i) D(z)[i] = D(x)[i] * D(y)[i];
}
void div(N_Vector x, N_Vector y, N_Vector z) {
    for (int i = 0; i < kN; ++i) D(z)[i] = D(x)[i] / D(y)[i];
}
void scale(realtype c, N_Vector x, N_Vector z) {
    for (int i = 0; i < kN; ++i) D(z)[i] = c * D(x)[i];
}
void abs_(N_Vector x, N_Vector z) {
    for (int i = 0; i < kN; ++i) D(z)[i] = std::abs(D(x)[i]);
}
void inv(N_Vector x, N_Vector z) {
    for (int i = 0; i < kN; ++i) D(z)[i] = 1.0 / D(x)[i];
}
void add_const(N_Vector x, realtype b, N_Vector z) {
    for (int i = 0; i < kN; ++i) D(z)[i] = D(x)[i] + b;
}
realtype max_norm(N_Vector x) { return std::max(std::abs(D(x)[0]), std::abs(D(x)[1])); }
realtype wsqr_sum(N_Vector x, N_Vector w) {
    const double a = D(x)[0] * D(w)[0], b = D(x)[1] * D(w)[1];
    return a * a + b * b;
}
realtype wrms_norm(N_Vector x, N_Vector w) { return std::sqrt(wsqr_sum(x, w) / kN); }
realtype min_(N_Vector x) { return std::min(D(x)[0], D(x)[1]); }
int linear_combination(int n, realtype* c, N_Vector* X, N_Vector z) {
    double acc[kN];
    for (int i = 0; i < kN; ++i) acc[i] = c[0] * D(X[0])[i];
    for (int k = 1; k < n; ++k)
        for (int i = 0; i < kN; ++i) acc[i] += c[k] * D(X[k])[i];
    for (int i = 0; i < kN; ++i) D(z)[i] = acc[i];  // z may be one of the X (CVODE passes z == X[0])
    return 0;
}
int scale_add_multi(int n, realtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
    const double x0 = D(x)[0], x1 = D(x)[1];
    for (int k = 0; k < n; ++k) {
        D(Z[k])[0] = a[k] * x0 + D(Y[k])[0];
        D(Z[k])[1] = a[k] * x1 + D(Y[k])[1];
    }
    return 0;
}
int scale_vector_array(int n, realtype* c, N_Vector* X, N_Vector* Z) {
    for (int k = 0; k < n; ++k) scale(c[k], X[k], Z[k]);
    return 0;
}

} // namespace

struct CompactVectorOps {
    static CompactVectorArena::Slot* slot(N_Vector v) { return reinterpret_cast<CompactVectorArena::Slot*>(v); }

    static N_Vector clone(N_Vector w) {
        auto* a = static_cast<CompactContent*>(w->content)->arena;
        return a->take(w->sunctx);  // data is not copied: N_VClone's contract (CVODE initialises clones itself)
    }
    static void destroy(N_Vector v) {
        if (!v) return;
        auto* s = slot(v);
        if (s->c.heap) delete s;
    }
    // The serial ops with clone and destroy replaced; built once, shared by every compact vector.
    static N_Vector_Ops table(SUNContext ctx) {
        static _generic_N_Vector_Ops ops = [ctx] {
            N_Vector tmpl = N_VNew_Serial(CompactVectorArena::kLength, ctx);
            if (!tmpl) throw SolverError("kinetics: SUNDIALS could not create a serial N_Vector template");
            _generic_N_Vector_Ops o = *tmpl->ops;
            N_VDestroy(tmpl);
            o.nvclone = &clone;
            o.nvcloneempty = nullptr;  // an empty clone would have no data block; nothing CVODE uses needs it
            o.nvdestroy = &destroy;
            o.nvlinearsum = &linear_sum;
            o.nvconst = &constant;
            o.nvprod = &prod;
            o.nvdiv = &div;
            o.nvscale = &scale;
            o.nvabs = &abs_;
            o.nvinv = &inv;
            o.nvaddconst = &add_const;
            o.nvmaxnorm = o.nvmaxnormlocal = &max_norm;
            o.nvwrmsnorm = &wrms_norm;
            o.nvwsqrsumlocal = &wsqr_sum;
            o.nvmin = o.nvminlocal = &min_;
            o.nvlinearcombination = &linear_combination;
            o.nvscaleaddmulti = &scale_add_multi;
            o.nvscalevectorarray = &scale_vector_array;
            return o;
        }();
        return &ops;
    }
};

CompactVectorArena::CompactVectorArena(SUNContext ctx, std::size_t slots)
    : ctx_(ctx), slots_(new Slot[slots]), capacity_(slots) {}

CompactVectorArena::~CompactVectorArena() = default;

N_Vector CompactVectorArena::take(SUNContext ctx) {
    Slot* s = nullptr;
    if (used_ < capacity_) {
        s = &slots_[used_++];
        s->c.heap = false;
    } else {
        s = new Slot;  // only at solver construction (CVODE clones there), never in the step loop
        s->c.heap = true;
        ++heap_;
    }
    s->v.content = &s->c;
    s->v.ops = CompactVectorOps::table(ctx);
    s->v.sunctx = ctx;
    s->c.serial.length = kLength;
    s->c.serial.own_data = SUNFALSE;  // the slot owns the data; the serial destroy is never called on it
    s->c.serial.data = s->data;
    s->c.arena = this;
    for (auto& x : s->data) x = 0.0;
    return &s->v;
}

N_Vector CompactVectorArena::make() { return take(ctx_); }

} // namespace shockdem::kinetics
