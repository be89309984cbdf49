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
    bonds.require_no_dead("plastic relaxation");
    const std::size_t n = p.size(), nb = bonds.size(), nc = contacts.size();
    const long nl = static_cast<long>(n), nbl = static_cast<long>(nb), ncl = static_cast<long>(nc);
    const bool par = n >= min_parallel_elements();
    bw_.resize(3 * nb);
    cw_.resize(3 * nc);
    dxx_.resize(n);
    dxy_.resize(n);
    tau_.resize(n);
    mean_.resize(n);
    released_.resize(nb);
    work_.resize(nb);
    df_.resize(nb);
    dmm_.resize(n);
    heat.resize(n);
    const double* x = p.x.data();
    const double* y = p.y.data();
    const double* r = p.radius.data();
    const double* lam = p.lambda.data();
    double* e_pl = bonds.plastic_strain.data();
    double* xi = bonds.rest_factor.data();
    const double k_flow = 0.5 * params_.flow_stress;
    const double rate = 1.0 / (2.0 * G_ * params_.relaxation_time);
    const bool mean_to_eos = params_.mean_to_eos;
    std::visit(
        [&](const auto& law) {
            const auto pair_lambda = [&](std::uint32_t i, std::uint32_t j) { return mixed ? 0.5 * (lam[i] + lam[j]) : 0.0; };
            // 1/2 F l n n^T = 1/2 (F / l) (dx, dy)(dx, dy)^T of one pair's elastic force, as (xx, yy, xy) into out;
            // a contact (compression only) pushes only while it overlaps.
            const auto pair_virial = [&](std::uint32_t i, std::uint32_t j, double l0, bool compression_only, double* out) {
                const double dx = x[j] - x[i], dy = box.min_image_dy(y[j] - y[i]);
                const double r2 = dx * dx + dy * dy;
                const double f = compression_only && !(r2 < l0 * l0) ? 0.0 : 0.5 * h * law.psi(r2 / (l0 * l0), pair_lambda(i, j));
                out[0] = f * dx * dx;
                out[1] = f * dy * dy;
                out[2] = f * dx * dy;
            };
#pragma omp parallel if (par)
            {
                // 1. per pair: 1/2 F l n n^T = 1/2 (F / l) (dx, dy)(dx, dy)^T of the elastic force (no damping)
#pragma omp for schedule(static) nowait
                for (long bl = 0; bl < nbl; ++bl) {
                    const std::size_t b = static_cast<std::size_t>(bl);
                    const std::uint32_t i = bonds.i[b], j = bonds.j[b];
                    pair_virial(i, j, (r[i] + r[j]) * xi[b], false, &bw_[3 * b]);
                }
#pragma omp for schedule(static)
                for (long cl = 0; cl < ncl; ++cl) {
                    const std::size_t c = static_cast<std::size_t>(cl);
                    const std::uint32_t i = contacts.i[c], j = contacts.j[c];
                    pair_virial(i, j, r[i] + r[j], true, &cw_[3 * c]);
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
                    dxx_[i] = c * d;  // the deviatoric rate: D_dev = c (d, sxy; sxy, -d)
                    dxy_[i] = c * sxy;
                    dmm_[i] = c * mm;  // the mean part's rate
                    // the plastic work of the deviatoric part, V s:D_dev dt = V c 2 tau^2 dt >= 0: the element's heat
                    heat[i] = dt * A * c * 2.0 * tau * tau;
                }
                // 3. per bond: e -= dt n^T D n at fixed positions, the deviatoric part first, then the mean part.
                //    The energy each changes: the pair energy after minus before, and the closing half kick's
                //    term (model_work.hpp). The deviatoric part's is released as heat; the mean part's is the
                //    model's correction toward the EOS (either sign) and is booked as model work.
#pragma omp for schedule(static)
                for (long bl = 0; bl < nbl; ++bl) {
                    const std::size_t b = static_cast<std::size_t>(bl);
                    const std::uint32_t i = bonds.i[b], j = bonds.j[b];
                    const double dx = x[j] - x[i], dy = box.min_image_dy(y[j] - y[i]);
                    const double r2 = dx * dx + dy * dy;
                    // n^T D_dev n with D_dev = (a, c; c, -a): a (nx^2 - ny^2) + 2 c nx ny
                    const double n_dev = 0.5 * ((dxx_[i] + dxx_[j]) * (dx * dx - dy * dy) +
                                                2.0 * (dxy_[i] + dxy_[j]) * dx * dy) / r2;
                    const double n_mean = 0.5 * (dmm_[i] + dmm_[j]);
                    released_[b] = 0.0;
                    work_[b] = 0.0;
                    df_[b] = 0.0;
                    if (n_dev == 0.0 && n_mean == 0.0) continue;
                    const double lm = pair_lambda(i, j), base = r[i] + r[j], l = std::sqrt(r2);
                    const auto energy_force = [&](double l0, double& u, double& f) {
                        u = h * l0 * l0 * law.energy(l / l0, lm);
                        f = h * law.psi(r2 / (l0 * l0), lm);
                    };
                    double u0, f0, f_start;
                    energy_force(base * xi[b], u0, f0);
                    f_start = f0;
                    // One part of the update: e_b -= dt * rate; returns the pair energy's change and moves (u0, f0).
                    const auto step_part = [&](double rate) {
                        e_pl[b] -= dt * rate;
                        xi[b] = std::exp(e_pl[b]);
                        double u1, f1;
                        energy_force(base * xi[b], u1, f1);
                        const double du = u1 - u0;
                        u0 = u1;
                        f0 = f1;
                        return du;
                    };
                    if (n_dev != 0.0) released_[b] = -step_part(n_dev);
                    if (n_mean != 0.0) work_[b] = step_part(n_mean);
                    df_[b] = f0 - f_start;  // the change of the bond's F / l (kick_work)
                }
            }
        },
        law_v);
    // The model work: the mean part's, and what the deviatoric part changed in the pair energies beyond the heat
    // booked (serial sums in bond / element order: the same for any thread count).
    double released = 0.0, work = 0.0, booked = 0.0;
    for (std::size_t b = 0; b < nb; ++b) {
        released += released_[b];
        work += work_[b];
    }
    for (std::size_t i = 0; i < n; ++i) booked += heat[i];
    heat_total_ += booked;
    released_total_ += released;
    mean_work_total_ += work;
    return work + (booked - released);
}

} // namespace shockdem::dem

namespace shockdem::dem {

double PlasticRelaxation::kick_work(const Particles& p, const Box& box, const BondList& bonds,
                                    const std::vector<double>& inv_mass, double dt) const {
    bonds.require_no_dead("plastic relaxation's kick work");
    const std::size_t n = p.size();
    const double hdt = 0.5 * dt;
    const double* x = p.x.data();
    const double* y = p.y.data();
    // Per element in index order, its bonds in PairIndex order: the same sum for any thread count (serial).
    double w = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        if (inv_mass[i] == 0.0) continue;  // a driven element: no kick
        double gx = 0.0, gy = 0.0;  // the change of the force on i
        for (std::uint32_t k = bonds.index.end_start[i]; k < bonds.index.end_start[i + 1]; ++k) {
            const std::uint32_t end = bonds.index.ends[k], b = PairIndex::pair_of(end);
            if (df_[b] == 0.0) continue;
            const std::uint32_t bi = bonds.i[b], bj = bonds.j[b];
            const double dx = x[bj] - x[bi], dy = box.min_image_dy(y[bj] - y[bi]);
            const double sign = PairIndex::is_second(end) ? 1.0 : -1.0;  // the force on j is (F / l)(dx, dy)
            gx += sign * df_[b] * dx;
            gy += sign * df_[b] * dy;
        }
        if (gx == 0.0 && gy == 0.0) continue;
        const double im = inv_mass[i], m = 1.0 / im;
        const double ux1 = p.vx[i] + hdt * p.fx[i] * im, uy1 = p.vy[i] + hdt * p.fy[i] * im;
        const double ux0 = p.vx[i] + hdt * (p.fx[i] - gx) * im, uy0 = p.vy[i] + hdt * (p.fy[i] - gy) * im;
        w += 0.5 * m * ((ux1 * ux1 + uy1 * uy1) - (ux0 * ux0 + uy0 * uy0));
    }
    return w;
}

} // namespace shockdem::dem
