#pragma once
// The polycrystal decks (cases/poly_coarse.toml, cases/poly_fine.toml) as the verification cases use them: the
// builder's parameters at the CI size (run::quick_poly_overrides: 810 um x 135 um, the decks' grain sizes) or at
// full size, and a cached multi-seed study per (deck, speed, seeds, orders, quick) shared by the study rows.
#include "dem/geometry/polycrystal.hpp"
#include "run/poly_study.hpp"

#include <string>
#include <vector>

namespace shockdem::verification::poly {

std::string deck_path(const std::string& name);  // "poly_coarse" -> <source>/cases/poly_coarse.toml
dem::PolycrystalParams builder_params(const std::string& name, bool quick, const std::vector<std::string>& sets = {});
const run::PolyStudy& study(const std::string& name, double speed_m_s, unsigned seeds, const std::vector<int>& orders,
                            bool quick);

} // namespace shockdem::verification::poly
