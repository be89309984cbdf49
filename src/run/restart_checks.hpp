#pragma once
// What a restart checks before it continues from a checkpoint (shockdem run --restart): that the checkpoint was
// made by this deck and material (the fingerprint: the normalised deck without the keys a restart may change,
// io::kRestartMayChange), and that the restored state is one a run can reach: finite numbers everywhere, step
// >= 0 and consistent with the time, the deck's time step. Each failure is an InputError naming the file and
// the key or dataset (exit 2): a tampered or foreign checkpoint must not continue silently.
#include "coupling/transition_coupling.hpp"
#include "dem/simulation.hpp"
#include "io/deck.hpp"
#include "run/checkpoint.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace shockdem::run {

// 64-bit FNV-1a of the lines joined by '\n' (stable across builds and machines).
std::int64_t fingerprint_hash(const std::string& text);
std::string fingerprint_text(const std::vector<std::string>& lines);
// Sets c.fingerprint_text and c.fingerprint_hash from the deck.
void stamp_fingerprint(const io::Deck& deck, RunCounters& c);

void check_same_deck(const io::Deck& deck, const RunCounters& c, const std::string& file);
// deck_dt: the time step the deck gives (before the checkpoint replaced it).
void check_restored_state(dem::Simulation& sim, coupling::TransitionCoupling* coupling, double deck_dt,
                          const std::string& file);

} // namespace shockdem::run
