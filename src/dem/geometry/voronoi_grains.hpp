#pragma once
// A 2D Voronoi tessellation of the model rectangle [0, length) x [0, width), periodic in y (spec §4.2): grain k
// is the set of points nearer to seed k than to any other seed or periodic image of a seed. The seeds and each
// grain's lattice angle come from one seeded generator, so the same seed gives the same grains bit for bit on
// every platform (no std:: distributions, whose algorithms are implementation-defined).
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace shockdem::dem {

// std::mt19937_64's raw output sequence is fixed by the C++ standard; the conversion to [0, 1) is ours.
class SeededUniform {
public:
    explicit SeededUniform(std::uint64_t seed) : engine_(seed) {}
    double next() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // uniform in [0, 1), 53 bits
private:
    std::mt19937_64 engine_;
};

struct VoronoiGrains {
    double length = 0.0, width = 0.0;  // [m]
    std::vector<double> seed_x, seed_y, angle_deg;  // per grain; angle in [0, 60)

    std::size_t size() const { return seed_x.size(); }
    // The grain whose seed (image) is nearest to (x, y); image_shift receives the y shift (0, +width, -width) of
    // that seed's image, so a point kept for grain k at image 0 lies in the cell of k's original seed.
    std::size_t nearest(double x, double y, double* image_shift = nullptr) const;
    // Distance from (x, y), inside the cell of grain k at image `shift`, to that cell's boundary: the smallest
    // distance to a bisector with any other seed image (a Voronoi cell is the intersection of those half-planes).
    double distance_to_boundary(double x, double y, std::size_t k, double shift = 0.0) const;
};

// VoronoiGrains::nearest and ::distance_to_boundary for many queries, with the same answers bit for bit (ties
// included): the seed images (0, +width, -width) bucketed on a square grid and searched ring by ring outward
// from the query until a bound shows that no farther ring can hold a nearer image (a nearer bisector). The
// brute-force members stay the definition; this is how the builder asks them (O(1) per query, not O(grains)).
// `g` must outlive the locator.
class GrainLocator {
public:
    explicit GrainLocator(const VoronoiGrains& g);
    std::size_t nearest(double x, double y, double* image_shift = nullptr) const;
    double distance_to_boundary(double x, double y, std::size_t k, double shift = 0.0) const;

private:
    struct Image { double x, y; std::uint32_t grain, s; };  // a seed image: y = seed_y + shifts_[s]
    // f(image) for every image in the cells at Chebyshev distance m from the cell of (x, y).
    template <class F> void for_each_in_ring(double x, double y, long m, F&& f) const;
    long max_ring(double x, double y) const;  // the farthest ring that still meets the grid
    const VoronoiGrains* g_;
    double shifts_[3];
    double cell_ = 1.0, y0_ = 0.0;  // square cells of side cell_, rows from y0_ = -width
    long nx_ = 1, ny_ = 1;
    std::vector<std::uint32_t> start_;  // images of cell c: images_[start_[c] .. start_[c + 1])
    std::vector<Image> images_;
};

// `count` seeds uniform in the rectangle, each grain an angle uniform in [0, 60) (or fixed_angle_deg >= 0 for all).
VoronoiGrains random_voronoi_grains(double length, double width, std::size_t count, std::uint64_t seed,
                                    double fixed_angle_deg = -1.0);

} // namespace shockdem::dem
