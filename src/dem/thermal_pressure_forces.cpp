#include "dem/thermal_pressure_forces.hpp"

#include "core/parallel.hpp"
#include "dem/block_sum.hpp"
#include "dem/force_pass.hpp"
#include "dem/pair_diagnostics.hpp"
#include "dem/pair_terms.hpp"

#include <cstddef>
#include <limits>

namespace shockdem::dem {
namespace {

constexpr std::size_t kCoef = 5;  // (m11, m12, m21, m22, c) per element

// The force on a bond's second element (its first gets minus it): ci, cj the ends' coefficients, (dx, dy) the
// current and (dX, dY) the reference bond vector from the first to the second.
inline void bond_force(const double* ci, const double* cj, double dx, double dy, double dX, double dY, double& gx,
                       double& gy) {
    const double m11 = ci[0] + cj[0], m12 = ci[1] + cj[1], m21 = ci[2] + cj[2], m22 = ci[3] + cj[3];
    const double c = (ci[4] + cj[4]) * (1.0 / (dX * dX + dY * dY));
    gx = m11 * dX + m12 * dY + c * dx;
    gy = m21 * dX + m22 * dY + c * dy;
}

struct Period {  // the y minimum image of the pair passes (pair_terms.hpp)
    double L, halfL;
    explicit Period(const Box& box)
        : L(box.periodic_y ? box.Ly() : 0.0),
          halfL(box.periodic_y ? 0.5 * box.Ly() : std::numeric_limits<double>::infinity()) {}
};

} // namespace

void ThermalPressureForces::coefficients(const VolumeRatioCalculator& strain, double h, const Particles& p) {
    const std::size_t n = p.size();
    const StrainShape& shape = strain.shape();
    const StrainSums* sums = strain.element_sums().data();
    const StrainShape::Form* form = strain.element_form().data();
    const double* pth = p.thermal_pressure.data();
    const double* area = p.cell_area.data();
    double* coef = coef_.data();
    const long nl = static_cast<long>(n);
#pragma omp for schedule(static)
    for (long kl = 0; kl < nl; ++kl) {
        const std::size_t k = static_cast<std::size_t>(kl);
        const double pV0 = pth[k] * area[k] * h;  // p_k V0_k [J]
        double* ck = coef + kCoef * k;
        ck[0] = ck[1] = ck[2] = ck[3] = ck[4] = 0.0;
        if (form[k] == StrainShape::Form::Affine) {
            // p V0 dJ/dA = p V0 cof(A) / det B
            const StrainSums& a = sums[k];
            const double s = pV0 * shape.inv_detB(k);
            ck[0] = s * a.a22;
            ck[1] = -s * a.a21;
            ck[2] = -s * a.a12;
            ck[3] = s * a.a11;
        } else if (form[k] == StrainShape::Form::NonAffine) {
            ck[4] = 2.0 * pV0 * shape.inv_count(k);
        }
    }
}

void ThermalPressureForces::add_forces(const VolumeRatioCalculator& strain, double h, const Box& box,
                                       const BondList& bonds, Particles& p) {
    bonds.require_no_dead("thermal-pressure forces");
    const std::size_t n = p.size(), nb = bonds.size();
    coef_.resize(kCoef * n);
    g_.resize(2 * nb);
    const Period per(box);
    const std::uint32_t* I = bonds.i.data();
    const std::uint32_t* Jn = bonds.j.data();
    const double* x = p.x.data();
    const double* y = p.y.data();
    const double* rdx = bonds.ref_dx.data();
    const double* rdy = bonds.ref_dy.data();
    const double* coef = coef_.data();
    double* g = g_.data();
    double* fx = p.fx.data();
    double* fy = p.fy.data();
    const detail::GatherSet set(detail::PairSet{&bonds.index, {g, nullptr, nullptr}, nb});
    const long nbl = static_cast<long>(nb), nl = static_cast<long>(n);
#pragma omp parallel if (n >= min_parallel_elements())
    {
        coefficients(strain, h, p);  // (its loop's implicit barrier: every coefficient is written before it is read)
#pragma omp for schedule(static)
        for (long e = 0; e < nbl; ++e) {
            const std::uint32_t i = I[e], j = Jn[e];
            const double dx = x[j] - x[i], dy = min_image_y(y[j] - y[i], per.L, per.halfL);
            bond_force(coef + kCoef * i, coef + kCoef * j, dx, dy, rdx[e], rdy[e], g[2 * e], g[2 * e + 1]);
        }
#pragma omp for schedule(static)
        for (long kl = 0; kl < nl; ++kl) {
            const std::size_t k = static_cast<std::size_t>(kl);
            detail::Vec2 f = {0.0, 0.0};
            double unused_pw = 0.0, unused_hq = 0.0;
            detail::gather_set<NoDamping, NoConduction>(k, set, f, unused_pw, unused_hq);
            fx[k] += f[0];
            fy[k] += f[1];
        }
    }
}

void ThermalPressureForces::add_virial(const VolumeRatioCalculator& strain, double h, const Box& box,
                                       const BondList& bonds, const Particles& p, std::vector<double>& wxx,
                                       std::vector<double>& wyy, std::vector<double>& wxy) {
    bonds.require_no_dead("thermal-pressure virial");
    coef_.resize(kCoef * p.size());
    coefficients(strain, h, p);  // outside a parallel region: serial
    const Period per(box);
    const double* coef = coef_.data();
    for (std::size_t e = 0; e < bonds.size(); ++e) {
        const std::uint32_t i = bonds.i[e], j = bonds.j[e];
        const double dx = p.x[j] - p.x[i], dy = min_image_y(p.y[j] - p.y[i], per.L, per.halfL);
        double gx, gy;
        bond_force(coef + kCoef * i, coef + kCoef * j, dx, dy, bonds.ref_dx[e], bonds.ref_dy[e], gx, gy);
        // half of t (x) dx to each end (compression positive, as the pair virial: a pushing t has t . dx > 0)
        add_to_both_ends(i, j, 0.5 * gx * dx, 0.5 * gy * dy, 0.25 * (gx * dy + gy * dx), wxx, wyy, wxy);
    }
}

double thermal_pressure_work(const Particles& p, double h, const std::vector<double>& J_old,
                             const std::vector<double>& J_new, std::vector<double>& work) {
    const std::size_t n = p.size();
    work.resize(n);
    const double* pth = p.thermal_pressure.data();
    const double* area = p.cell_area.data();
    double* w = work.data();
    return block_sum(n, [&](std::size_t i) {
        w[i] = 0.5 * pth[i] * (area[i] * h) * (J_new[i] - J_old[i]);
        return w[i];
    });
}

} // namespace shockdem::dem
