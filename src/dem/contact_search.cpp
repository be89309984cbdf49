#include "dem/contact_search.hpp"

#include "core/parallel.hpp"
#include "dem/block_sum.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace shockdem::dem {
namespace {

// target = min(target, v) where several blocks (threads) may lower the same entry: the result, the smallest value
// offered, does not depend on the order of the updates. A NaN never lowers.
void lower_shared(double& target, double v) {
    std::atomic_ref<double> a(target);
    double cur = a.load(std::memory_order_relaxed);
    while (v < cur && !a.compare_exchange_weak(cur, v, std::memory_order_relaxed)) {
    }
}

// The inputs of the half search, shared read-only by every block.
struct PairSearch {
    const CellGrid& grid;
    const double* radius;
    // Bonded partners above each element, never candidates: bonds have i < j and are sorted by i, so element i's
    // are partner[partner_start[i] .. partner_start[i + 1]) with the bonds' CSR offsets and second elements.
    const std::uint32_t* partner_start;
    const std::uint32_t* partner;
    double skin;  // a pair closer than this (surface to surface) is a candidate
    const std::uint8_t* owned;  // null: every element; else a pair with no owned end is left out (domain.hpp)
};

// Candidates i < j for the i of [lo, hi), in search order, and the other pairs in range (the near pairs, also in
// search order) with their gaps: into gap[] for the block's own elements (plain loads and stores, no locked
// instruction: no other block writes them; i's own minimum is kept in a register), into far[] for a j in a later
// block (shared: the atomic min).
template <class Block>
void search_block(const PairSearch& s, std::size_t lo, std::size_t hi, double* gap, double* far, Block& out) {
    out.per_element.assign(hi - lo, 0);
    out.i.clear();
    out.j.clear();
    out.near_i.clear();
    out.near_j.clear();
    out.wall.clear();
    // A block's candidates grow as found (a lattice has a handful per thousand elements, a compressed one up to three
    // per element): kept between rebuilds, so the capacity settles at the largest count a block has had.
    const double* r = s.radius;
    const double skin = s.skin;
    const std::uint8_t* owned = s.owned;
    for (std::size_t i = lo; i < hi; ++i) {
        const bool ghost_i = owned != nullptr && owned[i] == 0;
        const std::uint32_t* bonded = s.partner + s.partner_start[i];
        const std::uint32_t* bonded_end = s.partner + s.partner_start[i + 1];
        const double ri = r[i];
        double gi = gap[i];  // already lowered by this block's earlier elements
        std::uint32_t found = 0;
        s.grid.for_each_neighbour<true>(i, [&](std::uint32_t j, double dx, double dy) {
            if (ghost_i && owned[j] == 0) return;
            for (const std::uint32_t* b = bonded; b != bonded_end; ++b)  // about three: a plain scan
                if (*b == j) return;
            const double g = std::sqrt(dx * dx + dy * dy) - ri - r[j];
            if (g < skin) {
                out.i.push_back(static_cast<std::uint32_t>(i));
                out.j.push_back(j);
                ++found;
            } else {
                out.near_i.push_back(static_cast<std::uint32_t>(i));
                out.near_j.push_back(j);
                gi = std::min(gi, g);
                if (j < hi) gap[j] = std::min(gap[j], g);
                else lower_shared(far[j], g);
            }
        });
        gap[i] = gi;
        out.per_element[i - lo] = found;
    }
}

// Gap of element i to the mirror wall at xw [m] (negative: across it).
inline double wall_gap(double x, double r, double xw) { return x - xw - r; }

// Surface-to-surface gap of pair (i, j) at the current positions and radii [m] (the staleness check's and the
// promotion's one expression, so both classify a pair alike).
inline double gap_now(const double* x, const double* y, const double* r, const Box& box, std::uint32_t i, std::uint32_t j) {
    const double dx = x[j] - x[i], dy = box.min_image_dy(y[j] - y[i]);
    return std::sqrt(dx * dx + dy * dy) - r[i] - r[j];
}

} // namespace

double ContactSearch::range_for(const Particles& p, const Box& box, double skin, double margin) {
    double rmax = 0.0;
    for (double r : p.radius) rmax = std::max(rmax, r);
    return range_for(rmax, box, skin, margin);
}

double ContactSearch::range_for(double rmax, const Box& box, double skin, double margin) {
    const double range = std::max(skin, margin);
    if (!box.periodic_y) return range;
    return std::max(skin, std::min(range, 0.5 * box.Ly() - 2.0 * rmax));
}

void ContactSearch::rebuild(const Particles& p, const Box& box, const BondList& bonds,
                            const std::vector<std::uint32_t>& bond_start, const ContactSearchParams& sp,
                            ContactList& c) {
    bonds.require_no_dead("contact search");
    const std::size_t n = p.size();
    const double skin = sp.skin, range = sp.range;
    // gap[]: lowered only by the element's own block; far[]: by blocks below it. reach = min(gap, far) / 2.
    std::vector<double>& gap = c.reach;
    gap.assign(n, range);
    std::vector<double>& far = far_gap_;
    far.assign(n, range);
    const std::size_t nblocks = (n + kBlock - 1) / kBlock;
    const long nbl = static_cast<long>(nblocks);
    const bool par = n >= min_parallel_elements();
    blocks_.resize(nblocks);
    if (n >= 2) {
        grid_.build(p, box, range, sp.frame);
        const PairSearch search{grid_, p.radius.data(), bond_start.data(), bonds.j.data(), skin,
                                sp.domain ? sp.domain->owned().data() : nullptr};
#pragma omp parallel for schedule(static) if (par)
        for (long blk = 0; blk < nbl; ++blk) {
            const std::size_t lo = static_cast<std::size_t>(blk) * kBlock, hi = std::min(n, lo + kBlock);
            search_block(search, lo, hi, gap.data(), far.data(), blocks_[static_cast<std::size_t>(blk)]);
        }
    } else {
        for (Block& s : blocks_) {  // no pair: at most one block, of n elements
            s.per_element.assign(n, 0);
            s.i.clear();
            s.j.clear();
            s.near_i.clear();
            s.near_j.clear();
            s.wall.clear();
        }
    }
    // Join the blocks in order: where each block's pairs start (serial, one number per block), then per block the
    // pairs, CSR offsets, reaches and reference state (parallel, each block its own ranges).
    std::vector<std::size_t> first_pair(nblocks + 1, 0), first_near(nblocks + 1, 0);
    for (std::size_t b = 0; b < nblocks; ++b) {
        first_pair[b + 1] = first_pair[b] + blocks_[b].i.size();
        first_near[b + 1] = first_near[b] + blocks_[b].near_i.size();
    }
    c.i.resize(first_pair[nblocks]);
    c.j.resize(first_pair[nblocks]);
    c.near_i.resize(first_near[nblocks]);
    c.near_j.resize(first_near[nblocks]);
    std::vector<std::uint32_t>& start = c.index.start;
    start.resize(n + 1);
    start[0] = 0;
    c.radius_ref.resize(n);
    c.x_ref.resize(n);
    c.y_ref.resize(n);
    const bool mirror = sp.wall.kind == WallKind::Mirror;
    const double xw = sp.wall.x;
#pragma omp parallel for schedule(static) if (par)
    for (long blk = 0; blk < nbl; ++blk) {
        const std::size_t b = static_cast<std::size_t>(blk);
        const std::size_t lo = b * kBlock, hi = std::min(n, (b + 1) * kBlock);
        Block& s = blocks_[b];
        std::copy(s.i.begin(), s.i.end(), c.i.begin() + static_cast<std::ptrdiff_t>(first_pair[b]));
        std::copy(s.j.begin(), s.j.end(), c.j.begin() + static_cast<std::ptrdiff_t>(first_pair[b]));
        std::copy(s.near_i.begin(), s.near_i.end(), c.near_i.begin() + static_cast<std::ptrdiff_t>(first_near[b]));
        std::copy(s.near_j.begin(), s.near_j.end(), c.near_j.begin() + static_cast<std::ptrdiff_t>(first_near[b]));
        std::size_t at = first_pair[b];
        double least = std::numeric_limits<double>::infinity();
        for (std::size_t i = lo; i < hi; ++i) {
            at += s.per_element[i - lo];
            start[i + 1] = static_cast<std::uint32_t>(at);
            const double reach = 0.5 * std::min(c.reach[i], far[i]);
            c.reach[i] = reach;
            least = std::min(least, reach);
            // The wall's candidates: elements within the skin of it (the others are checked on their positions).
            if (mirror && wall_gap(p.x[i], p.radius[i], xw) < skin) s.wall.push_back(static_cast<std::uint32_t>(i));
        }
        s.min_reach = least;
        const auto from = static_cast<std::ptrdiff_t>(lo), to = static_cast<std::ptrdiff_t>(hi);
        std::copy(p.radius.begin() + from, p.radius.begin() + to, c.radius_ref.begin() + from);
        std::copy(p.x.begin() + from, p.x.begin() + to, c.x_ref.begin() + from);
        std::copy(p.y.begin() + from, p.y.begin() + to, c.y_ref.begin() + from);
    }
    c.wall.clear();
    c.min_reach = std::numeric_limits<double>::infinity();
    for (const Block& s : blocks_) {
        c.wall.insert(c.wall.end(), s.wall.begin(), s.wall.end());
        c.min_reach = std::min(c.min_reach, s.min_reach);
    }
    if (sp.domain) {
        // The ghosts' reaches are their owners' (here they lack the near pairs beyond the ghost layer); the smallest
        // reach is then the whole model's.
        sp.domain->update_ghosts(c.reach);
        c.min_reach = sp.domain->min_over_processes(*std::min_element(c.reach.begin(), c.reach.end()));
    }
    c.index.build_ends(c.i, c.j, n);
    // The blocks' near pairs are in the list now: their buffers go (a compressed lattice has three per element, so
    // keeping a second copy between rebuilds would cost 24 B per element); the allocator reuses the memory next time.
    for (Block& s : blocks_) {
        std::vector<std::uint32_t>().swap(s.near_i);
        std::vector<std::uint32_t>().swap(s.near_j);
    }
    c.far_reach = 0.5 * range;
    c.slack = c.min_reach;
    if (mirror) {
        // The elements off the wall list keep off the wall by at least their build gap (>= skin) minus travel.
        double least = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < n; ++i) {
            const double g = wall_gap(p.x[i], p.radius[i], xw);
            if (g >= skin) least = std::min(least, g);
        }
        if (sp.domain) least = sp.domain->min_over_processes(least);
        c.slack = std::min(c.slack, least);
    }
    c.travel = 0.0;
    ++c.builds;
}

bool ContactSearch::stale(const Particles& p, const Box& box, const ContactSearchParams& sp, bool radii_may_change,
                          ContactList& c) {
    if (!std::isfinite(c.travel)) return true;  // forced (a restored list without its gate, or an explicit request)
    const std::size_t n = p.size();
    const long nl = static_cast<long>(n);
    const bool par = n >= min_parallel_elements();
    // Every reduction here is a max / min / or: exact, so the same for any thread count.
    const double* rad = p.radius.data();
    const double* rr = c.radius_ref.data();
    double growth = 0.0;
    if (radii_may_change) {
#pragma omp parallel for schedule(static) reduction(max : growth) if (par)
        for (long i = 0; i < nl; ++i) growth = std::max(growth, rad[i] - rr[i]);
    }
    Domain* const dom = sp.domain;
    if (dom) growth = dom->max_over_processes(growth);
    // Gate: since the last check no element moved more than `travel`, so nothing can have reached its margin
    // while travel + growth stays below the smallest slack left at that check.
    if (c.travel + growth < c.slack) return false;
    // Exact check. The criterion holds for any common vector c, so it is chosen here, from the displacements it
    // tests: the centre of their bounding box (a body moving rigidly has |D_i - c| = 0 whatever its speed). A shift
    // carried over from the previous check lags by the motion since then; the first check after a build had none,
    // so a body moving into the wall failed it as soon as its travel passed the smallest reach (measured: 117 of
    // the 271 rebuilds of the coarse polycrystal's uncoupled impact to 0.5 us).
    const double* x = p.x.data();
    const double* y = p.y.data();
    const double* xr = c.x_ref.data();
    const double* yr = c.y_ref.data();
    const double* reach = c.reach.data();
    const Box b = box;
    double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
#pragma omp parallel for schedule(static) reduction(max : hi_x, hi_y) reduction(min : lo_x, lo_y) if (par)
    for (long i = 0; i < nl; ++i) {
        const double Dx = x[i] - xr[i], Dy = b.min_image_dy(y[i] - yr[i]);
        lo_x = std::min(lo_x, Dx);
        hi_x = std::max(hi_x, Dx);
        lo_y = std::min(lo_y, Dy);
        hi_y = std::max(hi_y, Dy);
    }
    if (dom) {
        double box4[4] = {-lo_x, hi_x, -lo_y, hi_y};
        dom->max_over_processes(box4);
        lo_x = -box4[0];
        hi_x = box4[1];
        lo_y = -box4[2];
        hi_y = box4[3];
    }
    const double sx = 0.5 * (lo_x + hi_x), sy = 0.5 * (lo_y + hi_y);
    // Per element e_i = |D_i - c| + growth_i. Below half its reach (the reach: half the smallest build gap of its
    // near pairs): cold, none of its pairs can close unless the other end is hot, and its slack is reach_i - e_i
    // (the gate keeps it below its reach, so the next check is not due at once). Past half its reach but below the
    // far reach (half the search range: no pair beyond the range can have closed): hot, its near pairs are checked
    // on their gaps now, its slack far reach - e_i. Past the far reach: stale. And, off the wall list at the build
    // (gap >= skin then), it must not touch the wall now; its slack is the gap now with the radius of the build
    // (the gate adds the growth since the build).
    const bool mirror = sp.wall.kind == WallKind::Mirror;
    const double xw = sp.wall.x, skin = sp.skin, far_reach = c.far_reach;
    hot_.resize(n);
    std::uint8_t* hot = hot_.data();
    int stale = 0, any_hot = 0;
    double slack = 1e300;
#pragma omp parallel for schedule(static) reduction(max : stale, any_hot) reduction(min : slack) if (par)
    for (long i = 0; i < nl; ++i) {
        const double ex = x[i] - xr[i] - sx, ey = b.min_image_dy(y[i] - yr[i]) - sy;
        const double g = radii_may_change ? std::max(0.0, rad[i] - rr[i]) : 0.0;
        const double e = std::sqrt(ex * ex + ey * ey) + g;
        const int h = !(e < 0.5 * reach[i]);
        double s = h ? far_reach - e : reach[i] - e;
        int bad = !(s > 0.0);
        if (mirror && wall_gap(xr[i], rr[i], xw) >= skin) {
            bad |= !(wall_gap(x[i], rad[i], xw) > 0.0);
            s = std::min(s, wall_gap(x[i], rr[i], xw));
        }
        hot[i] = static_cast<std::uint8_t>(h);
        any_hot = std::max(any_hot, h);
        stale = std::max(stale, bad);
        slack = std::min(slack, s);
    }
    if (dom) {
        double v[3] = {static_cast<double>(stale), static_cast<double>(any_hot), -slack};
        dom->max_over_processes(v);
        stale = v[0] > 0.0;
        any_hot = v[1] > 0.0;
        slack = -v[2];
    }
    if (!stale && any_hot) {
        // The near pairs with a hot end on their gaps now (current radii). One closer than the skin becomes a
        // candidate here, as a rebuild would make it (a candidate needs no reach; the element's reach, from the build
        // gaps of all its near pairs, stays a valid bound for the others). Every other may close by
        // 2 (travel + growth) before the next check: half its gap is slack.
        const std::uint32_t* ni = c.near_i.data();
        const std::uint32_t* nj = c.near_j.data();
        const long np = static_cast<long>(c.near_i.size());
        int promote = 0;
#pragma omp parallel for schedule(static) reduction(max : promote) reduction(min : slack) if (par)
        for (long k = 0; k < np; ++k) {
            const std::uint32_t i = ni[k], j = nj[k];
            if (!(hot[i] | hot[j])) continue;
            const double gap = gap_now(x, y, rad, b, i, j);
            if (gap < skin) promote = 1;  // (a NaN gap is no candidate: it fails below, as stale)
            else slack = std::min(slack, 0.5 * gap);
            stale = std::max(stale, static_cast<int>(std::isnan(gap)));
        }
        if (dom) {  // (a process's promotions are its own pairs': no reduction)
            double v[2] = {static_cast<double>(stale), -slack};
            dom->max_over_processes(v);
            stale = v[0] > 0.0;
            slack = -v[1];
        }
        if (promote && !stale) promote_near_pairs(p, box, skin, hot, dom ? dom->owned().data() : nullptr, c);
    }
    if (stale) return true;
    c.slack = slack;
    c.travel = 0.0;
    return false;
}

void ContactSearch::promote_near_pairs(const Particles& p, const Box& box, double skin, const std::uint8_t* hot,
                                       const std::uint8_t* owned, ContactList& c) {
    // Serial, in near-list order (the same list for any thread count); rare: a few pairs per event.
    std::vector<std::uint32_t> pi, pj;
    std::size_t kept = 0;
    for (std::size_t k = 0; k < c.near_i.size(); ++k) {
        const std::uint32_t i = c.near_i[k], j = c.near_j[k];
        if (hot[i] | hot[j]) {
            if (gap_now(p.x.data(), p.y.data(), p.radius.data(), box, i, j) < skin) {
                pi.push_back(i);
                pj.push_back(j);
                continue;
            }
        }
        c.near_i[kept] = i;
        c.near_j[kept] = j;
        ++kept;
    }
    c.near_i.resize(kept);
    c.near_j.resize(kept);
    add_pairs(pi, pj, c);
    c.index.build(c.i, c.j, p.size());
    std::int64_t counted = static_cast<std::int64_t>(pi.size());
    if (owned) counted = std::count_if(pi.begin(), pi.end(), [&](std::uint32_t i) { return owned[i] != 0; });
    c.promoted += counted;
}

void ContactSearch::add_pairs(const std::vector<std::uint32_t>& I, const std::vector<std::uint32_t>& J, ContactList& c) {
    if (I.empty()) return;
    // Merge: the list stays sorted by i, the new pairs of an i after its existing ones, in the order given.
    std::vector<std::size_t> order(I.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return I[a] < I[b]; });
    std::vector<std::uint32_t> ni, nj;
    ni.reserve(c.i.size() + I.size());
    nj.reserve(c.i.size() + I.size());
    std::size_t e = 0;
    for (const std::size_t k : order) {
        while (e < c.i.size() && c.i[e] <= I[k]) {
            ni.push_back(c.i[e]);
            nj.push_back(c.j[e]);
            ++e;
        }
        ni.push_back(I[k]);
        nj.push_back(J[k]);
    }
    for (; e < c.i.size(); ++e) {
        ni.push_back(c.i[e]);
        nj.push_back(c.j[e]);
    }
    c.i.swap(ni);
    c.j.swap(nj);
}

} // namespace shockdem::dem
