#pragma once
// The volume ratio J of an element from its bonds (diagnostics.hpp states the definition and the non-affine guard):
// J = det F, F = (sum_b dx_b dX_b^T)(sum_b dX_b dX_b^T)^-1, dx the current and dX the reference bond vector.
// The per-bond part, strain_products(), is the same seen from either end (dx and dX both change sign), so a bond's
// products are formed once, in a pass over the bonds (with an AVX-512 twin, simd_kernels.hpp), and summed by both
// elements, each in increasing bond index: J has one set of bits for any thread count.
#include "dem/box.hpp"
#include "dem/pairs.hpp"
#include "dem/particles.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace shockdem::dem {

// A bond's products: (dx dX, dx dY, dy dX, dy dY) into quad[0..3] and |dx|^2 / |dX|^2 into s2 (the pass keeps the
// four of every bond side by side, 32 bytes a bond, and the fifth in an array of its own: an element reads each of its
// bonds' products from one line).
inline void strain_products(double dx, double dy, double dX, double dY, double* quad, double* s2) {
    quad[0] = dx * dX;
    quad[1] = dx * dY;
    quad[2] = dy * dX;
    quad[3] = dy * dY;
    *s2 = (dx * dx + dy * dy) * (1.0 / (dX * dX + dY * dY));
}

struct StrainSums {  // A = sum dx dX^T and sum s^2 of one element's bonds
    double a11 = 0.0, a12 = 0.0, a21 = 0.0, a22 = 0.0, s2 = 0.0;
    void add(const double* quad, double s2_bond) {
        a11 += quad[0];
        a12 += quad[1];
        a21 += quad[2];
        a22 += quad[3];
        s2 += s2_bond;
    }
};

// The reference configuration's part of J, kept while the bond list is unchanged: per element 1 / det B (0 where its
// bonds do not span 2D: J = 1) and 1 / (its bond count) (0 without bonds), B = sum dX dX^T over its bonds in
// increasing bond index.
class StrainShape {
public:
    // J / mean(s^2) outside [kNonAffineLow, 1 / kNonAffineHigh]: non-affine, use mean(s^2).
    static constexpr double kNonAffineLow = 0.8, kNonAffineHigh = 0.95;

    // Up to date for this bond list (taken again when it changed: bonds only ever break, which shortens the list;
    // a rebuilt list is a new allocation).
    void update(std::size_t n, const BondList& bonds, const PairIndex& index);
    // After bonds broke (dead in the list, pairs.hpp: left out) or were removed (the list and its index compacted):
    // only the elements that lost one are taken again.
    void bonds_removed(const BondList& bonds, const PairIndex& index, const std::vector<std::uint32_t>& elements);

    // Which function of the bonds J is for an element (its gradient is the thermal-pressure force,
    // thermal_pressure_forces.hpp): det A / det B, the non-affine mean(s^2), or the constant 1.
    enum class Form : std::uint8_t { Fixed, Affine, NonAffine };

    double volume_ratio(std::size_t k, const StrainSums& a) const {
        Form form;
        return volume_ratio(k, a, form);
    }
    double volume_ratio(std::size_t k, const StrainSums& a, Form& form) const {
        double J = 1.0;
        form = Form::Fixed;
        if (inv_detB_[k] != 0.0) {
            J = (a.a11 * a.a22 - a.a12 * a.a21) * inv_detB_[k];
            form = Form::Affine;
        }
        // Non-affine neighbourhood (diagnostics.hpp): the bonds kept their lengths but rotated.
        if (inv_count_[k] != 0.0) {
            const double iso = a.s2 * inv_count_[k];
            if (J < kNonAffineLow * iso || J * kNonAffineHigh > iso) {
                J = iso;
                form = Form::NonAffine;
            }
        }
        return J;
    }
    // 1 / det B (0: the bonds do not span 2D) and 1 / (bond count) (0: no bonds) of element k.
    double inv_detB(std::size_t k) const { return inv_detB_[k]; }
    double inv_count(std::size_t k) const { return inv_count_[k]; }
    std::size_t memory_bytes() const { return heap_bytes(inv_detB_, inv_count_); }

private:
    void take(std::size_t k, const BondList& bonds, const PairIndex& index);
    std::vector<double> inv_detB_, inv_count_;
    std::size_t elements_ = 0, bonds_ = 0;
    const double* bond_data_ = nullptr;  // the bond list the shape was taken from
};

// J of every element, allocation-free after the first call: the products pass over the bonds, then each element's
// sum over its bonds (PairIndex::ends of the list's own index when it carries one), in parallel from
// min_parallel_elements() on. The stepper gives it to an element model that asks (element_model.hpp); the snapshots'
// J is the same function of the same positions.
class VolumeRatioCalculator {
public:
    void compute(const Particles& p, const Box& box, const BondList& bonds, std::vector<double>& J);
    // True: compute() also keeps every element's sums A, s^2 and the form of its J (element_sums(), element_form(),
    // shape()), for the thermal-pressure forces at the same positions (thermal_pressure_forces.hpp). Off by default:
    // the J-only callers store nothing more.
    void keep_element_sums(bool keep) { keep_ = keep; }
    const std::vector<StrainSums>& element_sums() const { return sums_; }
    const std::vector<StrainShape::Form>& element_form() const { return form_; }
    const StrainShape& shape() const { return shape_; }
    std::size_t memory_bytes() const {
        return shape_.memory_bytes() + index_.memory_bytes() + heap_bytes(quad_, s2_, sums_, form_);
    }
    // The bond list lost bonds of these elements (Simulation::break_bonds; list and index compacted).
    void bonds_removed(const BondList& bonds, const std::vector<std::uint32_t>& elements) {
        shape_.bonds_removed(bonds, bonds.index, elements);
    }

private:
    StrainShape shape_;
    PairIndex index_;  // for a bond list that carries no index of its own
    std::vector<double> quad_, s2_;
    bool keep_ = false;
    std::vector<StrainSums> sums_;  // of the last compute() when keep_
    std::vector<StrainShape::Form> form_;
};

} // namespace shockdem::dem
