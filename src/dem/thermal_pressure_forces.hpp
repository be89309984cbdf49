#pragma once
// The forces of an isotropic element stress set by the element model: the thermal pressure p_i of
// Particles::thermal_pressure (ElementModel::applies_thermal_pressure; the pair laws carry the cold part of the
// stress, this adds p_i on top).
//
// Element i's volume is V_i = J_i V0_i, V0_i = cell_area_i h (the reference volume of the diagnostics and the
// stepper), J_i the volume ratio from its bonds (strain.hpp). Over a step -sum_i p_i V_i(x) is a potential with p held
// fixed, so the force on neighbour j through bond b of element i is f = p_i V0_i dJ_i/d(dx_b) and i gets -f, with the
// gradient of whichever function J_i is (StrainShape::Form):
//   affine      J = det A / det B   dJ/d(dx_b) = cof(A) dX_b / det B  (= J A^-T dX_b, no inverse needed)
//   non-affine  J = mean(s^2)       dJ/d(dx_b) = (2/n) dx_b / |dX_b|^2
//   fixed       J = 1               no force (bonds not spanning 2D)
// A = sum_b dx_b dX_b^T, B = sum_b dX_b dX_b^T, dx / dX the current / reference bond vectors pointing away from the
// element, n its bond count. A bond b = (i, j), dX_b from i to j, is the same seen from either end (dx and dX both
// flip), so its force on j is
//   t_b = (M_i + M_j) dX_b + (c_i + c_j) dx_b / |dX_b|^2,   M_k = p_k V0_k cof(A_k) / det B_k,  c_k = 2 p_k V0_k / n_k
// (M_k = 0 unless affine, c_k = 0 unless non-affine), and -t_b on i. Hence:
//   - momentum: equal and opposite per bond, the forces sum to zero;
//   - work: sum f . delta_x = sum_i p_i delta V_i to first order in delta_x (the exact gradient);
//   - virial: in any homogeneous deformation of a perfect lattice with uniform p, sum_b t_b (x) dx_b over an element's
//     bonds is M A^T = p V0 J A^-T A^T = p V I: the stress rises by exactly p.
// The pass runs on the sums A and the forms of the J the stepper formed at these positions for the element model
// (VolumeRatioCalculator::keep_element_sums), so nothing of J is computed twice. Three loops: per-element
// coefficients, per-bond forces, then each element sums its bonds in the gather's order (force_pass.hpp: its own
// bonds, then those it is second of, each in increasing bond index): the same bits for any thread count. Scalar code.
#include "dem/box.hpp"
#include "dem/pairs.hpp"
#include "dem/particles.hpp"
#include "dem/strain.hpp"

#include <vector>

namespace shockdem::dem {

class ThermalPressureForces {
public:
    // Adds every element's thermal-pressure force to p.fx, p.fy. `strain` holds the sums of its last compute() at p's
    // positions over `bonds` (keep_element_sums on), `bonds` carries its index (pairs.hpp), h the thickness [m].
    void add_forces(const VolumeRatioCalculator& strain, double h, const Box& box, const BondList& bonds, Particles& p);

    // The thermal forces' virial: per element 1/2 sum_b t_b (x) dx_b over its bonds (each bond's half to each end, as
    // pair_virial_sums splits a pair's), added to wxx, wyy and wxy (the symmetric part: t_b is not central). Serial
    // (output times), same operands as add_forces.
    void add_virial(const VolumeRatioCalculator& strain, double h, const Box& box, const BondList& bonds,
                    const Particles& p, std::vector<double>& wxx, std::vector<double>& wyy, std::vector<double>& wxy);
    std::size_t memory_bytes() const { return heap_bytes(coef_, g_); }

private:
    // coef_ (sized by the caller) for every element; an orphaned `omp for` (serial outside a parallel region).
    void coefficients(const VolumeRatioCalculator& strain, double h, const Particles& p);
    std::vector<double> coef_;  // per element (m11, m12, m21, m22, c) of the last call
    std::vector<double> g_;     // per bond the force on its second element (gx, gy interleaved) [N]
};

// The work of the thermal-pressure forces on the lattice booked at step n: per element
// work_i = p_i V0_i (J_i(n+1) - J_i(n-1)) / 2 [J], V0_i = cell_area_i h, p_i = p_i(n) the thermal pressure of the forces
// F(n) (the value on entry to the step's advance()). Velocity Verlet gives the kinetic energy (F(n) + F(n+1))/2 . dx(n)
// per drift, i.e. sum_n F(n) . (dx(n) + dx(n-1))/2, and F(n) . dx = p dV up to curvature terms that cancel between
// the two halves: the centred volume change makes the ledger second order in dt (the forward one, p(n) (J(n+1) - J(n)),
// is only first order when p varies). Returns their sum (fixed blocks, block_sum.hpp: the same bits for any thread count).
double thermal_pressure_work(const Particles& p, double h, const std::vector<double>& J_old,
                             const std::vector<double>& J_new, std::vector<double>& work);

} // namespace shockdem::dem
