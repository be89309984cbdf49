#include "ranks/slab_domain.hpp"

#include "core/error.hpp"
#include "ranks/ranks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#ifdef SHOCKDEM_HAVE_MPI
#include <mpi.h>
#endif

namespace shockdem::ranks {
namespace {

#ifdef SHOCKDEM_HAVE_MPI
void check(int rc, const char* what) {
    if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}
int count_of(std::size_t n, const char* what) {
    if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        throw SolverError(fmt::format("domain: {} of {} values is beyond one MPI message", what, n));
    return static_cast<int>(n);
}
#endif

// Adds the seconds of its scope to a total (communication_s()).
class Clock {
public:
    explicit Clock(double& total) : total_(total), t0_(std::chrono::steady_clock::now()) {}
    ~Clock() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
    Clock(const Clock&) = delete;
    Clock& operator=(const Clock&) = delete;

private:
    double& total_;
    std::chrono::steady_clock::time_point t0_;
};

// An element's record when it becomes a ghost: the global slot, Particles::double_arrays() (17), body, grain and id
// (integers below 2^53: exact as doubles).
constexpr std::size_t kRecord = 1 + 17 + 3;

// Where global slot g is among the local slots (sorted), or npos.
std::size_t local_slot(const std::vector<std::uint32_t>& gid, std::uint32_t g) {
    const auto it = std::lower_bound(gid.begin(), gid.end(), g);
    return it != gid.end() && *it == g ? static_cast<std::size_t>(it - gid.begin()) : static_cast<std::size_t>(-1);
}

} // namespace

SlabDomain::SlabDomain(const dem::Configuration& whole) : rank_(ranks::rank()), size_(ranks::size()) {
    partition(whole, {});
}

void SlabDomain::partition(const dem::Configuration& whole, std::span<const double> weights) {
    const dem::Particles& p = whole.particles;
    const std::size_t n = p.size();
    whole_size_ = n;
    if (n > std::numeric_limits<std::uint32_t>::max() / 2) throw InputError("domain: too many elements");
    if (static_cast<std::size_t>(size_) > n) throw InputError(fmt::format("domain: {} ranks for {} elements", size_, n));
    if (!weights.empty() && weights.size() != n) throw std::logic_error("SlabDomain::partition: a weight per element");
    for (const std::int64_t id : p.id)
        if (std::abs(static_cast<double>(id)) >= 9007199254740992.0)
            throw InputError(fmt::format("domain: element id {} beyond 2^53", id));
    // Slabs of equal weight (equal counts without weights) in order of x (ties by slot): rank r takes the elements
    // whose weight before them lies in [W r / P, W (r + 1) / P), at least one each.
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return p.x[a] < p.x[b]; });
    const auto P = static_cast<std::size_t>(size_), r = static_cast<std::size_t>(rank_);
    std::size_t lo = n * r / P, hi = n * (r + 1) / P;
    if (!weights.empty()) {
        double total = 0.0;
        for (const double w : weights) total += w;
        std::vector<std::size_t> cut(P + 1, n);
        cut[0] = 0;
        double before = 0.0;
        std::size_t next = 1;
        for (std::size_t k = 0; k < n && next < P; ++k) {
            while (next < P && before >= total * static_cast<double>(next) / static_cast<double>(P)) cut[next++] = k;
            before += weights[order[k]];
        }
        for (std::size_t q = 1; q <= P; ++q) cut[q] = std::clamp(cut[q], cut[q - 1] + 1, n - (P - q));  // none empty
        cut[P] = n;
        lo = cut[r];
        hi = cut[r + 1];
    }
    gid_.assign(order.begin() + static_cast<std::ptrdiff_t>(lo), order.begin() + static_cast<std::ptrdiff_t>(hi));
    std::sort(gid_.begin(), gid_.end());
    owned_.assign(gid_.size(), 1);
    std::vector<std::uint8_t> mine_flag(n, 0);  // (the whole model is here anyway)
    for (const std::uint32_t g : gid_) mine_flag[g] = 1;
    // The bonds with an owned end, oriented i < j and sorted (the Simulation's order, simulation.cpp sort_bonds).
    const dem::BondList& b = whole.bonds;
    std::vector<std::size_t> mine;
    for (std::size_t k = 0; k < b.size(); ++k)
        if (mine_flag[b.i[k]] || mine_flag[b.j[k]]) mine.push_back(k);
    const auto first = [&](std::size_t k) { return std::min(b.i[k], b.j[k]); };
    const auto second = [&](std::size_t k) { return std::max(b.i[k], b.j[k]); };
    std::sort(mine.begin(), mine.end(), [&](std::size_t u, std::size_t v) {
        return first(u) != first(v) ? first(u) < first(v) : second(u) < second(v);
    });
    bond_i_.clear();
    bond_j_.clear();
    bond_dx_.clear();
    bond_dy_.clear();
    for (const std::size_t k : mine) {
        const double s = b.i[k] < b.j[k] ? 1.0 : -1.0;
        bond_i_.push_back(first(k));
        bond_j_.push_back(second(k));
        bond_dx_.push_back(s * b.ref_dx[k]);
        bond_dy_.push_back(s * b.ref_dy[k]);
    }
    send_.assign(P, {});
    recv_.assign(P, {});
    send_buf_.assign(P, {});
    recv_buf_.assign(P, {});
    first_ = true;
}

dem::Configuration SlabDomain::owned_configuration(const dem::Configuration& whole) const {
    dem::Configuration c;
    c.box = whole.box;
    c.diameter = whole.diameter;
    c.thickness = whole.thickness;
    c.density = whole.density;
    const std::size_t n = gid_.size();
    dem::Particles& q = c.particles;
    q.resize(n);
    const auto from = whole.particles.double_arrays();
    const auto to = q.double_arrays();
    for (std::size_t f = 0; f < from.size(); ++f)
        for (std::size_t s = 0; s < n; ++s) (*to[f])[s] = (*from[f])[gid_[s]];
    for (std::size_t s = 0; s < n; ++s) {
        q.body[s] = whole.particles.body[gid_[s]];
        q.grain[s] = whole.particles.grain[gid_[s]];
        q.id[s] = whole.particles.id[gid_[s]];
    }
    for (std::size_t k = 0; k < bond_i_.size(); ++k) {
        const std::size_t i = local_slot(gid_, bond_i_[k]), j = local_slot(gid_, bond_j_[k]);
        if (i == static_cast<std::size_t>(-1) || j == static_cast<std::size_t>(-1)) continue;  // to another rank's
        c.bonds.i.push_back(static_cast<std::uint32_t>(i));
        c.bonds.j.push_back(static_cast<std::uint32_t>(j));
        c.bonds.ref_dx.push_back(bond_dx_[k]);
        c.bonds.ref_dy.push_back(bond_dy_[k]);
    }
    return c;
}

std::size_t SlabDomain::ghost_count() const {
    return static_cast<std::size_t>(std::count(owned_.begin(), owned_.end(), std::uint8_t{0}));
}

void SlabDomain::max_over_processes(std::span<double> v) const { allreduce(v, true); }

void SlabDomain::allreduce(std::span<double> v, [[maybe_unused]] bool max) const {
    if (size_ == 1 || v.empty()) return;
#ifdef SHOCKDEM_HAVE_MPI
    const Clock clock(comm_s_);
    check(MPI_Allreduce(MPI_IN_PLACE, v.data(), count_of(v.size(), "a reduction"), MPI_DOUBLE, max ? MPI_MAX : MPI_SUM,
                        MPI_COMM_WORLD),
          "MPI_Allreduce");
#endif
}

std::vector<double> SlabDomain::gather_to_first(const std::vector<double>& mine) const {
    if (size_ == 1) return mine;
    std::vector<double> all;
#ifdef SHOCKDEM_HAVE_MPI
    const int n = count_of(mine.size(), "a gather");
    std::vector<int> counts(rank_ == 0 ? static_cast<std::size_t>(size_) : 0), at(counts.size());
    check(MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
    std::size_t total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
        at[r] = count_of(total, "a gather");
        total += static_cast<std::size_t>(counts[r]);
    }
    all.resize(total);
    check(MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), at.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD),
          "MPI_Gatherv");
#endif
    return all;
}

std::vector<std::vector<double>> SlabDomain::gather_owned(std::span<const std::vector<double>* const> fields) const {
    const std::size_t nf = fields.size();
    for (const auto* f : fields)
        if (f->size() != gid_.size()) throw std::logic_error("SlabDomain::gather_owned: not a per-element array");
    // Records of (global slot, the fields) for the owned elements.
    std::vector<double> mine;
    for (std::size_t s = 0; s < gid_.size(); ++s) {
        if (!owned_[s]) continue;
        mine.push_back(static_cast<double>(gid_[s]));
        for (const auto* f : fields) mine.push_back((*f)[s]);
    }
    const std::vector<double> all = gather_to_first(mine);
    std::vector<std::vector<double>> whole;
    if (rank_ != 0) return whole;
    whole.assign(nf, std::vector<double>(whole_size_, 0.0));
    const std::size_t rec = nf + 1;
    if (all.size() != rec * whole_size_) throw std::logic_error("SlabDomain::gather_owned: the ranks do not own every element once");
    for (std::size_t k = 0; k < whole_size_; ++k) {
        const double* r = all.data() + k * rec;
        const auto g = static_cast<std::size_t>(r[0]);
        for (std::size_t f = 0; f < nf; ++f) whole[f][g] = r[1 + f];
    }
    return whole;
}

void SlabDomain::sum_over_processes(std::span<double> v) const { allreduce(v, false); }

template <class Pack, class Unpack>
void SlabDomain::exchange(std::size_t fields, Pack&& pack, Unpack&& unpack) {
    if (size_ == 1) return;
#ifdef SHOCKDEM_HAVE_MPI
    std::vector<MPI_Request> req;
    req.reserve(2 * static_cast<std::size_t>(size_));
    for (int r = 0; r < size_; ++r) {
        const auto ru = static_cast<std::size_t>(r);
        if (recv_[ru].empty()) continue;
        recv_buf_[ru].resize(fields * recv_[ru].size());
        req.emplace_back();
        check(MPI_Irecv(recv_buf_[ru].data(), count_of(recv_buf_[ru].size(), "a ghost update"), MPI_DOUBLE, r, 1,
                        MPI_COMM_WORLD, &req.back()),
              "MPI_Irecv");
    }
    for (int r = 0; r < size_; ++r) {
        const auto ru = static_cast<std::size_t>(r);
        if (send_[ru].empty()) continue;
        std::vector<double>& buf = send_buf_[ru];
        buf.resize(fields * send_[ru].size());
        for (std::size_t k = 0; k < send_[ru].size(); ++k) pack(send_[ru][k], buf.data() + fields * k);
        req.emplace_back();
        check(MPI_Isend(buf.data(), count_of(buf.size(), "a ghost update"), MPI_DOUBLE, r, 1, MPI_COMM_WORLD, &req.back()),
              "MPI_Isend");
    }
    {
        const Clock clock(comm_s_);
        check(MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
    }
    for (int r = 0; r < size_; ++r) {
        const auto ru = static_cast<std::size_t>(r);
        for (std::size_t k = 0; k < recv_[ru].size(); ++k) unpack(recv_[ru][k], recv_buf_[ru].data() + fields * k);
    }
#else
    (void)fields;
    (void)pack;
    (void)unpack;
#endif
}

void SlabDomain::update_ghost_kinematics(dem::Particles& p) {
    exchange(
        4,
        [&](std::uint32_t s, double* o) {
            o[0] = p.x[s];
            o[1] = p.y[s];
            o[2] = p.vx[s];
            o[3] = p.vy[s];
        },
        [&](std::uint32_t s, const double* in) {
            p.x[s] = in[0];
            p.y[s] = in[1];
            p.vx[s] = in[2];
            p.vy[s] = in[3];
        });
}

void SlabDomain::update_ghosts(std::span<std::vector<double>* const> fields) {
    for (const auto* v : fields)
        if (v->size() != gid_.size()) throw std::logic_error("SlabDomain::update_ghosts: not a per-element array");
    const std::size_t nf = fields.size();
    exchange(
        nf,
        [&](std::uint32_t s, double* o) {
            for (std::size_t f = 0; f < nf; ++f) o[f] = (*fields[f])[s];
        },
        [&](std::uint32_t s, const double* in) {
            for (std::size_t f = 0; f < nf; ++f) (*fields[f])[s] = in[f];
        });
}

void SlabDomain::bonds_broken(const std::vector<std::uint32_t>& i, const std::vector<std::uint32_t>& j) {
    std::vector<std::size_t> gone;
    for (std::size_t k = 0; k < i.size(); ++k) {
        const std::uint32_t gi = gid_[i[k]], gj = gid_[j[k]];
        const auto at = std::lower_bound(bond_i_.begin(), bond_i_.end(), gi) - bond_i_.begin();
        std::size_t b = static_cast<std::size_t>(at);
        while (b < bond_i_.size() && bond_i_[b] == gi && bond_j_[b] != gj) ++b;
        if (b == bond_i_.size() || bond_i_[b] != gi) throw std::logic_error("SlabDomain::bonds_broken: not a bond of this rank");
        gone.push_back(b);
    }
    std::sort(gone.begin(), gone.end());
    dem::erase_positions(bond_i_, gone);
    dem::erase_positions(bond_j_, gone);
    dem::erase_positions(bond_dx_, gone);
    dem::erase_positions(bond_dy_, gone);
}

bool SlabDomain::rehalo(dem::Particles& p, dem::BondList& bonds, double halo_m) {
    if (p.size() != gid_.size()) throw std::logic_error("SlabDomain::rehalo: the particles are not this domain's");
    const auto P = static_cast<std::size_t>(size_);
    // 1: every rank's owned x range (min by negation, in one max reduction).
    std::vector<double> range(2 * P, std::numeric_limits<double>::lowest());
    const auto me = static_cast<std::size_t>(rank_);
    for (std::size_t s = 0; s < p.size(); ++s)
        if (owned_[s]) {
            range[2 * me] = std::max(range[2 * me], -p.x[s]);
            range[2 * me + 1] = std::max(range[2 * me + 1], p.x[s]);
        }
    max_over_processes(range);
    // 2: does every rank hold as ghosts the elements of this one within the halo of its range? Both lists increase.
    // Only the ranks whose widened range meets this one's owned range can need any (the neighbouring slabs): the others
    // cost a comparison, not a pass over the elements.
    const double my_lo = -range[2 * me], my_hi = range[2 * me + 1];
    const auto beyond = [&](std::size_t r, double widen) {
        return -range[2 * r] - widen > my_hi || range[2 * r + 1] + widen < my_lo;
    };
    int short_of = first_ ? 1 : 0;
    for (std::size_t r = 0; r < P && !short_of; ++r) {
        if (r == me || beyond(r, halo_m)) continue;  // none of this rank's elements is within its halo
        const double lo = -range[2 * r] - halo_m, hi = range[2 * r + 1] + halo_m;
        std::size_t k = 0;
        for (std::size_t s = 0; s < p.size() && !short_of; ++s) {
            if (!owned_[s] || !(p.x[s] >= lo && p.x[s] <= hi)) continue;
            while (k < send_[r].size() && send_[r][k] < s) ++k;
            short_of = !(k < send_[r].size() && send_[r][k] == s);
        }
    }
    if (max_over_processes(static_cast<double>(short_of)) == 0.0) return false;
    first_ = false;
    // 3: each rank gets the owned elements within the wider halo of its range, as records in increasing global slot.
    const double wide = (1.0 + kHaloMargin) * halo_m;
    const auto fields = p.double_arrays();
    std::vector<std::vector<double>> out(P);
    for (std::size_t r = 0; r < P; ++r) {
        if (r == me || beyond(r, wide)) continue;
        const double lo = -range[2 * r] - wide, hi = range[2 * r + 1] + wide;
        for (std::size_t s = 0; s < p.size(); ++s) {
            if (!owned_[s] || !(p.x[s] >= lo && p.x[s] <= hi)) continue;
            std::vector<double>& o = out[r];
            o.push_back(static_cast<double>(gid_[s]));
            for (const auto* f : fields) o.push_back((*f)[s]);
            o.push_back(static_cast<double>(p.body[s]));
            o.push_back(static_cast<double>(p.grain[s]));
            o.push_back(static_cast<double>(p.id[s]));
        }
    }
    std::vector<std::vector<double>> in(P);
#ifdef SHOCKDEM_HAVE_MPI
    if (size_ > 1) {
        std::vector<int> send_n(P), recv_n(P), send_at(P), recv_at(P);
        std::vector<double> sbuf;
        for (std::size_t r = 0; r < P; ++r) {
            send_at[r] = count_of(sbuf.size(), "a ghost layer");
            send_n[r] = count_of(out[r].size(), "a ghost layer");
            sbuf.insert(sbuf.end(), out[r].begin(), out[r].end());
        }
        check(MPI_Alltoall(send_n.data(), 1, MPI_INT, recv_n.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Alltoall");
        std::size_t total = 0;
        for (std::size_t r = 0; r < P; ++r) {
            recv_at[r] = count_of(total, "a ghost layer");
            total += static_cast<std::size_t>(recv_n[r]);
        }
        std::vector<double> rbuf(total);
        check(MPI_Alltoallv(sbuf.data(), send_n.data(), send_at.data(), MPI_DOUBLE, rbuf.data(), recv_n.data(),
                            recv_at.data(), MPI_DOUBLE, MPI_COMM_WORLD),
              "MPI_Alltoallv");
        for (std::size_t r = 0; r < P; ++r)
            in[r].assign(rbuf.begin() + recv_at[r], rbuf.begin() + recv_at[r] + recv_n[r]);
    }
#endif
    // 4: the new local set, owned and ghosts in increasing global slot.
    struct Entry {
        std::uint32_t gid;
        int from;            // -1: owned here (old slot in `at`), else the owner rank (record `at` of in[from])
        std::size_t at;
    };
    std::vector<Entry> all;
    for (std::size_t s = 0; s < p.size(); ++s)
        if (owned_[s]) all.push_back({gid_[s], -1, s});
    for (std::size_t r = 0; r < P; ++r)
        for (std::size_t k = 0; k * kRecord < in[r].size(); ++k)
            all.push_back({static_cast<std::uint32_t>(in[r][k * kRecord]), static_cast<int>(r), k});
    std::sort(all.begin(), all.end(), [](const Entry& a, const Entry& b) { return a.gid < b.gid; });
    dem::Particles q;
    q.resize(all.size());
    const auto to = q.double_arrays();
    std::vector<std::uint32_t> gid(all.size());
    std::vector<std::uint8_t> owned(all.size());
    for (auto& v : recv_) v.clear();
    for (std::size_t s = 0; s < all.size(); ++s) {
        const Entry& e = all[s];
        gid[s] = e.gid;
        if (e.from < 0) {
            for (std::size_t f = 0; f < to.size(); ++f) (*to[f])[s] = (*fields[f])[e.at];
            q.body[s] = p.body[e.at];
            q.grain[s] = p.grain[e.at];
            q.id[s] = p.id[e.at];
            owned[s] = 1;
        } else {
            const double* r = in[static_cast<std::size_t>(e.from)].data() + e.at * kRecord;
            for (std::size_t f = 0; f < to.size(); ++f) (*to[f])[s] = r[1 + f];
            q.body[s] = static_cast<std::int32_t>(r[18]);
            q.grain[s] = static_cast<std::int32_t>(r[19]);
            q.id[s] = static_cast<std::int64_t>(r[20]);
            recv_[static_cast<std::size_t>(e.from)].push_back(static_cast<std::uint32_t>(s));
        }
    }
    // The owned elements each rank now holds as ghosts, on the new slots (what was sent, in the order sent).
    for (std::size_t r = 0; r < P; ++r) {
        send_[r].clear();
        for (std::size_t k = 0; k * kRecord < out[r].size(); ++k)
            send_[r].push_back(static_cast<std::uint32_t>(local_slot(gid, static_cast<std::uint32_t>(out[r][k * kRecord]))));
    }
    // 5: the owned elements' bonds on the new slots (sorted by global slot: a monotone map keeps them sorted). The
    // first ends increase: found by walking the slots; the second by a search.
    dem::BondList nb;
    nb.i.reserve(bond_i_.size());
    nb.j.reserve(bond_i_.size());
    nb.ref_dx.reserve(bond_i_.size());
    nb.ref_dy.reserve(bond_i_.size());
    std::size_t walk = 0;
    for (std::size_t k = 0; k < bond_i_.size(); ++k) {
        while (walk < gid.size() && gid[walk] < bond_i_[k]) ++walk;
        const std::size_t i = walk < gid.size() && gid[walk] == bond_i_[k] ? walk : static_cast<std::size_t>(-1);
        const std::size_t j = local_slot(gid, bond_j_[k]);
        if (i == static_cast<std::size_t>(-1) || j == static_cast<std::size_t>(-1)) {
            const std::size_t known = i == static_cast<std::size_t>(-1) ? j : i;
            throw SolverError(fmt::format("domain: element id {} on rank {} is bonded to an element beyond its ghost layer "
                                          "({:.4g} m): a bond stretched past the contact search's reach",
                                          q.id[known], rank_, wide));
        }
        nb.i.push_back(static_cast<std::uint32_t>(i));
        nb.j.push_back(static_cast<std::uint32_t>(j));
        nb.ref_dx.push_back(bond_dx_[k]);
        nb.ref_dy.push_back(bond_dy_[k]);
    }
    p = std::move(q);
    bonds = std::move(nb);
    gid_ = std::move(gid);
    owned_ = std::move(owned);
    return true;
}

} // namespace shockdem::ranks
