#pragma once
// The polycrystal decks (cases/poly_coarse.toml, cases/poly_fine.toml) as the verification cases use them: the
// builder's parameters at the CI size (run::quick_poly_overrides: 810 um x 135 um, the decks' grain sizes) or at
// full size, and a multi-seed study of a deck.
#include "dem/geometry/polycrystal.hpp"
#include "run/poly_study.hpp"

#include <functional>
#include <string>
#include <vector>

namespace shockdem::verification::poly {

std::string deck_path(const std::string& name);  // "poly_coarse" -> <source>/cases/poly_coarse.toml
dem::PolycrystalParams builder_params(const std::string& name, bool quick, const std::vector<std::string>& sets = {});
// The study's runs go through run::for_each_in_parallel: inside `shockdem verify` they share the suite's workers.
// `on_case_done` is called after each run (serialised; any thread).
run::PolyStudy study(const std::string& name, double speed_m_s, unsigned seeds, const std::vector<int>& orders,
                     bool quick, std::function<void(const run::PolyCase&)> on_case_done = {});

} // namespace shockdem::verification::poly
