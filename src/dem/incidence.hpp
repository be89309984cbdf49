#pragma once
// Which pairs each particle takes a force from, in a fixed order: the gather half of the two-pass force
// evaluation (force_pass.hpp). Pairs are stored sorted by their first element i with CSR offsets (start[i] ..
// start[i+1]), so i's own pairs ("i side", force -g) are a contiguous range already; this is the transpose,
// the "j side" (force +g): for each particle j the indices of the pairs whose second element is j, in
// increasing pair index. Rebuilt whenever the pair list changes (bonds: a break; contacts: a rebuild).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace shockdem::dem {

struct Incidence {
    std::vector<std::uint32_t> start;  // size n + 1
    std::vector<std::uint32_t> pair;   // pair indices, grouped by second element, increasing within a group

    void build(const std::vector<std::uint32_t>& J, std::size_t n) {
        start.assign(n + 1, 0);
        for (const std::uint32_t j : J) ++start[j + 1];
        for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
        pair.resize(J.size());
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (std::size_t e = 0; e < J.size(); ++e) pair[fill[J[e]]++] = static_cast<std::uint32_t>(e);
    }
};

} // namespace shockdem::dem
