// PairIndex (dem/pairs.hpp): the in-place update after pairs are removed (what a bond break does) against the index
// built from scratch for the compacted list, entry for entry, over random lists and removals (one pair, a few, the
// first and the last pair, neighbours, a pair whose elements have no other pair).
#include "dem/pairs.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

using shockdem::dem::PairIndex;

namespace {

struct PairList {
    std::vector<std::uint32_t> i, j;
};

// About 3 pairs per element, i < j, sorted by (i, j): a bond list's shape.
PairList random_pairs(std::size_t n, std::mt19937& rng) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> s;
    std::uniform_int_distribution<std::uint32_t> el(0, static_cast<std::uint32_t>(n - 1));
    std::uniform_int_distribution<int> step(1, 12);
    for (std::size_t k = 0; k < 3 * n; ++k) {
        const std::uint32_t a = el(rng);
        const std::uint32_t b = std::min<std::uint32_t>(static_cast<std::uint32_t>(n - 1), a + static_cast<std::uint32_t>(step(rng)));
        if (a < b) s.insert({a, b});
    }
    PairList p;
    for (const auto& [a, b] : s) {
        p.i.push_back(a);
        p.j.push_back(b);
    }
    return p;
}

void check_removal(const PairList& list, std::vector<std::uint32_t> removed, std::size_t n) {
    std::sort(removed.begin(), removed.end());
    removed.erase(std::unique(removed.begin(), removed.end()), removed.end());
    PairIndex in_place;
    in_place.build(list.i, list.j, n);
    std::vector<std::uint32_t> first, second;
    PairList kept;
    for (std::size_t e = 0; e < list.i.size(); ++e) {
        if (std::binary_search(removed.begin(), removed.end(), static_cast<std::uint32_t>(e))) {
            first.push_back(list.i[e]);
            second.push_back(list.j[e]);
            continue;
        }
        kept.i.push_back(list.i[e]);
        kept.j.push_back(list.j[e]);
    }
    in_place.remove_pairs(removed, first, second);
    PairIndex fresh;
    fresh.build(kept.i, kept.j, n);
    CHECK(in_place.start == fresh.start);
    CHECK(in_place.end_start == fresh.end_start);
    CHECK(in_place.ends == fresh.ends);
}

} // namespace

TEST_CASE("PairIndex::remove_pairs gives the index of the compacted list", "[dem][pairs]") {
    std::mt19937 rng(7);
    for (const std::size_t n : {2u, 5u, 40u, 1000u}) {
        const PairList list = random_pairs(n, rng);
        const std::size_t np = list.i.size();
        REQUIRE(np >= 1);
        const auto last = static_cast<std::uint32_t>(np - 1);
        check_removal(list, {0}, n);
        check_removal(list, {last}, n);
        check_removal(list, {0, last}, n);
        if (np >= 3) check_removal(list, {1, 2}, n);  // neighbours in the list
        std::uniform_int_distribution<std::uint32_t> pick(0, last);
        for (const std::size_t k : {1u, 2u, 3u, 8u, 16u}) {
            for (int trial = 0; trial < 5; ++trial) {
                std::vector<std::uint32_t> r;
                for (std::size_t m = 0; m < std::min(k, np); ++m) r.push_back(pick(rng));
                check_removal(list, r, n);
            }
        }
        check_removal(list, std::vector<std::uint32_t>(1, last / 2), n);
    }
    // Every pair removed: an empty index with the elements' offsets all zero.
    std::mt19937 rng2(3);
    const PairList small = random_pairs(6, rng2);
    std::vector<std::uint32_t> all(small.i.size());
    for (std::size_t e = 0; e < all.size(); ++e) all[e] = static_cast<std::uint32_t>(e);
    check_removal(small, all, 6);
}
