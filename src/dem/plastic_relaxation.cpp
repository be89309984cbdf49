#include "dem/plastic_relaxation.hpp"

#include "core/parallel.hpp"
#include "dem/diagnostics.hpp"

#include <cmath>
#include <cstdint>

namespace shockdem::dem {

double lattice_shear_modulus(const BondLaw& law) { return 0.25 * std::sqrt(3.0) * bond_rest_stiffness(law); }

namespace {

// Per element: sum over its pairs (PairIndex order) of the per-pair triples w[3 e ..].
inline void add_pairs(const PairIndex& index, const double* w, std::size_t i, double& xx, double& yy, double& xy) {
    for (std::uint32_t k = index.end_start[i]; k < index.end_start[i + 1]; ++k) {
        const std::uint32_t e = PairIndex::pair_of(index.ends[k]);
        xx += w[3 * e];
        yy += w[3 * e + 1];
        xy += w[3 * e + 2];
    }
}

} // namespace

double PlasticRelaxation::apply(const BondLaw& law_v, const BondLawMaterial& material, bool mixed, double h,
                                double dt, const Particles& p, const Box& box, BondList& bonds,
                                const ContactList& contacts, std::span<const double> J, std::vector<double>& heat) {
    const std::size_t n = p.size(), nb = bonds.size(), nc = contacts.size();
    const long nl = static_cast<long>(n), nbl = static_cast<long>(nb), ncl = static_cast<long>(nc);
    const bool par = n >= min_parallel_elements();
    bw_.resize(3 * nb);
    cw_.resize(3 * nc);
    dxx_.resize(n);
    dyy_.resize(n);
    dxy_.resize(n);
    tau_.resize(n);
    mean_.resize(n);
    released_.resize(nb);
    heat.resize(n);
    const double* x = p.x.data();
    const double* y = p.y.data();
    const double* vx = p.vx.data();
    const double* vy = p.vy.data();
    const double* r = p.radius.data();
    const double* lam = p.lambda.data();
    double* e_pl = bonds.plastic_strain.data();
    double* xi = bonds.rest_factor.data();
    const double k_flow = 0.5 * params_.flow_stress;
    const double rate = 1.0 / (2.0 * G_ * params_.relaxation_time);
    const bool mean_to_eos = params_.mean_to_eos;
    const double hdt = 0.5 * dt;
    std::visit(
        [&](const auto& law) {
            const auto pair_lambda = [&](std::uint32_t i, std::uint32_t j) { return mixed ? 0.5 * (lam[i] + lam[j]) : 0.0; };
#pragma omp parallel if (par)
            {
                // 1. per pair: 1/2 F l n n^T = 1/2 (F / l) (dx, dy)(dx, dy)^T of the elastic force (no damping)
#pragma omp for schedule(static) nowait
                for (long bl = 0; bl < nbl; ++bl) {
                    const std::size_t b = static_cast<std::size_t>(bl);
                    const std::uint32_t i = bonds.i[b], j = bonds.j[b];
                    const double dx = x[j] - x[i], dy = box.min_image_dy(y[j] - y[i]);
                    const double l0 = (r[i] + r[j]) * xi[b];
                    const double f = 0.5 * h * law.psi((dx * dx + dy * dy) / (l0 * l0), pair_lambda(i, j));
                    bw_[3 * b] = f * dx * dx;
                    bw_[3 * b + 1] = f * dy * dy;
                    bw_[3 * b + 2] = f * dx * dy;
                }
#pragma omp for schedule(static)
                for (long cl = 0; cl < ncl; ++cl) {
                    const std::size_t c = static_cast<std::size_t>(cl);
                    const std::uint32_t i = contacts.i[c], j = contacts.j[c];
                    const double dx = x[j] - x[i], dy = box.min_image_dy(y[j] - y[i]);
                    const double l0 = r[i] + r[j], r2 = dx * dx + dy * dy;
                    const double f = r2 < l0 * l0 ? 0.5 * h * law.psi(r2 / (l0 * l0), pair_lambda(i, j)) : 0.0;
                    cw_[3 * c] = f * dx * dx;
                    cw_[3 * c + 1] = f * dy * dy;
                    cw_[3 * c + 2] = f * dx * dy;
                }
                // 2. per element: virial stress, max shear, the flow rate D (barrier: the omp for above)
#pragma omp for schedule(static)
                for (long il = 0; il < nl; ++il) {
                    const std::size_t i = static_cast<std::size_t>(il);
                    double sxx = 0.0, syy = 0.0, sxy = 0.0;
                    add_pairs(bonds.index, bw_.data(), i, sxx, syy, sxy);
                    add_pairs(contacts.index, cw_.data(), i, sxx, syy, sxy);
                    const double A = p.cell_area[i] * J[i] * h;
                    sxx /= A;
                    syy /= A;
                    sxy /= A;
                    const double m = 0.5 * (sxx + syy), d = 0.5 * (sxx - syy);
                    const double tau = std::sqrt(d * d + sxy * sxy);
                    tau_[i] = tau;
                    mean_[i] = m;
                    const double flow = tau > k_flow ? 1.0 - k_flow / tau : 0.0;
                    const double mm = mean_to_eos && flow > 0.0 ? m - element_pressure(material, J[i], lam[i]) : 0.0;
                    const double c = flow * rate;
                    dxx_[i] = c * (d + mm);
                    dyy_[i] = c * (-d + mm);
                    dxy_[i] = c * sxy;
                }
                // 3. per bond: e -= dt n^T D_mean n at fixed positions; the released energy (pair energy before
                //    minus after, and the closing half kick's term, model_work.hpp)
#pragma omp for schedule(static)
                for (long bl = 0; bl < nbl; ++bl) {
                    const std::size_t b = static_cast<std::size_t>(bl);
                    const std::uint32_t i = bonds.i[b], j = bonds.j[b];
                    const double dx = x[j] - x[i], dy = box.min_image_dy(y[j] - y[i]);
                    const double r2 = dx * dx + dy * dy;
                    const double nd = 0.5 * ((dxx_[i] + dxx_[j]) * dx * dx + (dyy_[i] + dyy_[j]) * dy * dy +
                                             2.0 * (dxy_[i] + dxy_[j]) * dx * dy) / r2;
                    if (nd == 0.0) {
                        released_[b] = 0.0;
                        continue;
                    }
                    const double lm = pair_lambda(i, j), base = r[i] + r[j], l = std::sqrt(r2);
                    const double l0_old = base * xi[b];
                    e_pl[b] -= dt * nd;
                    xi[b] = std::exp(e_pl[b]);
                    const double l0_new = base * xi[b];
                    const double u_old = h * l0_old * l0_old * law.energy(l / l0_old, lm);
                    const double u_new = h * l0_new * l0_new * law.energy(l / l0_new, lm);
                    const double f_old = h * law.psi(r2 / (l0_old * l0_old), lm);
                    const double f_new = h * law.psi(r2 / (l0_new * l0_new), lm);
                    const double dvd = dx * (vx[j] - vx[i]) + dy * (vy[j] - vy[i]);
                    released_[b] = -(u_new - u_old + hdt * (f_new - f_old) * dvd);
                }
                // 4. per element: half of each of its bonds' released energy
#pragma omp for schedule(static)
                for (long il = 0; il < nl; ++il) {
                    const std::size_t i = static_cast<std::size_t>(il);
                    double q = 0.0;
                    for (std::uint32_t k = bonds.index.end_start[i]; k < bonds.index.end_start[i + 1]; ++k)
                        q += 0.5 * released_[PairIndex::pair_of(bonds.index.ends[k])];
                    heat[i] = q;
                }
            }
        },
        law_v);
    double total = 0.0;  // serial, in element order: the same for any thread count (a diagnostic)
    for (std::size_t i = 0; i < n; ++i) total += heat[i];
    return total;
}

} // namespace shockdem::dem
