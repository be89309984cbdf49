#include "dem/model_work.hpp"

#include "core/parallel.hpp"
#include "dem/pair_terms.hpp"
#include "dem/simd_kernels.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace shockdem::dem {
namespace {

// The first element in [i, end) whose flags have a bit of `mask` (end if none). Flagged elements are a few per cent
// in a transformation front, so eight flags are tested per load.
std::size_t next_flagged(const std::vector<std::uint8_t>& flags, std::size_t i, std::size_t end, std::uint8_t mask) {
    const std::uint64_t mask8 = 0x0101010101010101ull * mask;
    for (; i + 8 <= end; i += 8) {
        std::uint64_t w;
        std::memcpy(&w, flags.data() + i, sizeof w);
        if (w & mask8) break;
    }
    while (i < end && !(flags[i] & mask)) ++i;
    return i;
}

} // namespace

void ModelWorkLedger::reset(const Particles& p) {
    lambda_seen_ = p.lambda;
    radius_seen_ = p.radius;
    flags_.assign(p.size(), 0);
    changed_list_.clear();
}

void ModelWorkLedger::release() {
    std::vector<double>().swap(lambda_seen_);
    std::vector<double>().swap(radius_seen_);
    std::vector<std::uint8_t>().swap(flags_);
    std::vector<std::uint32_t>().swap(changed_list_);
    std::vector<std::uint32_t>().swap(block_changed_);
}

double ModelWorkLedger::account(const BondLaw& law, double h, double dt, const Particles& p, const Box& box,
                                const BondList& bonds, const ContactList& contacts, const WallParams& wall,
                                const std::uint8_t* owned) {
    const std::size_t n = p.size();
    // Raw pointers: a byte store may alias anything, so through the containers every store would reload them.
    // Branch-free (bitwise or, no short circuit).
    std::uint8_t* flag = flags_.data();
    const double* lam = p.lambda.data();
    const double* rad = p.radius.data();
    const double* lam_seen = lambda_seen_.data();
    const double* rad_seen = radius_seen_.data();
    // The flags and the changed list in fixed blocks of elements, in parallel (a pass over every element each step:
    // serial, it was a tenth of the two-thread polycrystal's ledger); the list in element order whatever the threads.
    constexpr std::size_t kFlagBlock = 4096;
    const std::size_t nblk = (n + kFlagBlock - 1) / kFlagBlock;
    block_changed_.resize(nblk + 1);
    std::uint32_t* counts = block_changed_.data();
    const bool par = n >= min_parallel_elements();
#pragma omp parallel for schedule(static) if (par)
    for (std::size_t blk = 0; blk < nblk; ++blk) {
        std::uint32_t count = 0;
        for (std::size_t i = blk * kFlagBlock, e = std::min(n, i + kFlagBlock); i < e; ++i) {
            const std::uint8_t c = static_cast<std::uint8_t>((lam[i] != lam_seen[i]) | (rad[i] != rad_seen[i]));
            flag[i] = c;  // kChanged or 0
            count += c;
        }
        counts[blk + 1] = count;
    }
    counts[0] = 0;
    for (std::size_t blk = 0; blk < nblk; ++blk) counts[blk + 1] += counts[blk];
    changed_list_.resize(counts[nblk]);
    if (changed_list_.empty()) return 0.0;
    std::uint32_t* list = changed_list_.data();
#pragma omp parallel for schedule(static) if (par)
    for (std::size_t blk = 0; blk < nblk; ++blk) {
        std::uint32_t w = counts[blk];
        if (w == counts[blk + 1]) continue;
        const std::size_t e = std::min(n, (blk + 1) * kFlagBlock);
        for (std::size_t k = next_flagged(flags_, blk * kFlagBlock, e, kChanged); k < e; k = next_flagged(flags_, k + 1, e, kChanged))
            list[w++] = static_cast<std::uint32_t>(k);
    }
    if (table_.empty()) table_ = PairEnergyTable(law);
    const double* x = p.x.data();
    const double* y = p.y.data();
    const double* vx = p.vx.data();
    const double* vy = p.vy.data();
    const double hdt = 0.5 * dt;
    const PairEnergyTable& table = table_;
    double dU = 0.0;
    std::visit(
        [&](const auto& l) {
            // h l0^2 Phi and F / l = h psi of one pair at squared length r2, through the pair kernel (a contact out of
            // touch has neither).
            auto energy_force = [&](bool compression_only, double r2, double l0, double lm, double& e, double& f) {
                const double l0sq = l0 * l0;
                if (compression_only && r2 >= l0sq) {
                    e = f = 0.0;
                    return;
                }
                double phi_e = 0.0, psi = 0.0;
                table.evaluate(l, r2 / l0sq, lm, phi_e, psi);
                f = evaluate_pair<false>(NoDamping{}, NoConduction{}, h, psi, 0.0, 0.0, r2, l0sq, 0.0, 0.0, 0.0, 0.0, 0.0)
                        .f_over_r;
                e = h * l0sq * phi_e;
            };
            // xi (bonds under plastic relaxation, else nullptr): the bonds' plastic rest-length factors; the model
            // changes radii and lambda, not xi.
            auto pair_change = [&](bool compression_only, std::uint32_t i, std::uint32_t j, const double* xi,
                                   std::size_t b) {
                const double dx = x[j] - x[i], dy = box.min_image_dy(y[j] - y[i]);
                const double r2 = dx * dx + dy * dy;
                double e1, f1, e0, f0;
                const double l1 = rad[i] + rad[j], l0 = rad_seen[i] + rad_seen[j];
                energy_force(compression_only, r2, xi ? l1 * xi[b] : l1, 0.5 * (lam[i] + lam[j]), e1, f1);
                energy_force(compression_only, r2, xi ? l0 * xi[b] : l0, 0.5 * (lam_seen[i] + lam_seen[j]), e0, f0);
                // force on j = f_over_r (dx, dy), on i the opposite: the kick term is (dt/2) df (d . (v_j - v_i))
                const double dvd = dx * (vx[j] - vx[i]) + dy * (vy[j] - vy[i]);
                return e1 - e0 + hdt * (f1 - f0) * dvd;
            };
            // The pairs with a changed element, visited from the changed elements through the list's index (each
            // pair once: from its first element, or from its second when the first did not change), in fixed chunks
            // of the changed elements summed in chunk order: the same bits for any thread count. With AVX-512 (and
            // no plastic rest factors) the visited pairs are evaluated eight at a time (simd_kernels.hpp:
            // pair_change's operations, its bits) and added in the same order; a pair off the energy table's grid is
            // evaluated here.
            const bool simd = detail::simd_bond_pass_available();
            const PairEnergyTable::View tv = table.view();
            // dead: the bond list's broken bonds not yet removed (skipped: absent; pairs.hpp), else null.
            auto sum_pairs = [&](bool compression_only, const std::vector<std::uint32_t>& pi,
                                 const std::vector<std::uint32_t>& pj, const PairIndex& index, const double* rest_factor,
                                 const BondList* dead) {
                const bool batched = simd && rest_factor == nullptr;
                const detail::LedgerPairArgs la{x,         y,         vx,        vy,        rad,      rad_seen,
                                                lam,       lam_seen,  pi.data(), pj.data(), box.periodic_y,
                                                box.Ly(),  h,         hdt,       tv.c,      tv.q_min, tv.inv_dq,
                                                tv.n,      tv.nodes,  tv.intervals};
                constexpr std::size_t kChunks = 64;
                std::array<double, kChunks> part{};
                const std::uint32_t* changed = changed_list_.data();
                const std::uint32_t* start = index.end_start.data();
                const std::uint32_t* ends = index.ends.data();
                const std::size_t nc = changed_list_.size(), per = (nc + kChunks - 1) / kChunks;
#pragma omp parallel for schedule(static) if (n >= min_parallel_elements())
                for (std::size_t c = 0; c < kChunks; ++c) {
                    double s = 0.0;
                    constexpr std::size_t kBatch = 64;
                    std::uint32_t sel[kBatch];
                    double val[kBatch];
                    std::uint8_t off[kBatch];
                    std::size_t nsel = 0;
                    // A decomposed simulation's pair to another process's element counts half here (owned).
                    const auto share = [&](std::uint32_t b) { return 0.5 * (owned[pi[b]] + owned[pj[b]]); };
                    const auto flush = [&] {
                        detail::ledger_pairs_avx512(la, compression_only, sel, nsel, val, off);
                        for (std::size_t k = 0; k < nsel; ++k) {
                            const double v = off[k] ? pair_change(compression_only, pi[sel[k]], pj[sel[k]], nullptr, sel[k]) : val[k];
                            s += owned ? share(sel[k]) * v : v;
                        }
                        nsel = 0;
                    };
                    const std::size_t c_hi = std::min(nc, (c + 1) * per);
                    for (std::size_t u = std::min(nc, c * per); u < c_hi; ++u) {
                        const std::uint32_t k = changed[u];
                        for (std::uint32_t q = start[k]; q < start[k + 1]; ++q) {
                            const std::uint32_t b = PairIndex::pair_of(ends[q]);
                            if (PairIndex::is_second(ends[q]) && (flag[pi[b]] & kChanged)) continue;  // from its first
                            if (dead && dead->is_dead(b)) continue;
                            if (!batched) {
                                const double v = pair_change(compression_only, pi[b], pj[b], rest_factor, b);
                                s += owned ? share(b) * v : v;
                                continue;
                            }
                            sel[nsel++] = b;
                            if (nsel == kBatch) flush();
                        }
                    }
                    if (nsel > 0) flush();
                    part[c] = s;
                }
                double total = 0.0;
                for (const double v : part) total += v;
                return total;
            };
            dU += sum_pairs(false, bonds.i, bonds.j, bonds.index, bonds.plastic() ? bonds.rest_factor.data() : nullptr,
                            bonds.dead.empty() ? nullptr : &bonds);
            dU += sum_pairs(true, contacts.i, contacts.j, contacts.index, nullptr, nullptr);
            if (wall.kind == WallKind::Mirror) {
                for (const std::uint32_t i : contacts.wall) {
                    if (!(flag[i] & kChanged) || (owned && !owned[i])) continue;
                    const double dx = -2.0 * (x[i] - wall.x);
                    if (!(dx < 0.0)) continue;
                    double e1, f1, e0, f0;
                    energy_force(true, dx * dx, 2.0 * rad[i], lam[i], e1, f1);
                    energy_force(true, dx * dx, 2.0 * rad_seen[i], lam_seen[i], e0, f0);
                    // the image holds half the energy; element i takes the whole force (fx_i = -f_over_r dx)
                    dU += 0.5 * (e1 - e0) - hdt * (f1 - f0) * dx * vx[i];
                }
            }
        },
        law);
    for (const std::uint32_t i : changed_list_) {
        lambda_seen_[i] = lam[i];
        radius_seen_[i] = rad[i];
    }
    return dU;
}

} // namespace shockdem::dem
