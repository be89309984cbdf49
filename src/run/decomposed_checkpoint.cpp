// The checkpoint of a run decomposed over MPI ranks (run/checkpoint.hpp): the file one process writes, gathered to
// rank 0 (dem::Simulation::gather_whole_state for the mechanics, gather_model below for the transition), and a restart
// on any rank count that gives each rank its part of the restored whole model.
#include "run/checkpoint.hpp"

#include "io/checkpoint_archive.hpp"

#include <fmt/format.h>

#include <map>
#include <stdexcept>

namespace shockdem::run {
namespace {

using NamedState = dem::Simulation::NamedState;
using StateValue = dem::Simulation::StateValue;

// The transition's state (its visit_state) over the ranks: the arrays of one entry per element the model works on
// travel by the elements' global slots; its "coupling/" numbers (the ledger) are sums, the others (the clock) the same
// on every rank.
bool is_sum(const std::string& name) { return name.rfind("coupling/", 0) == 0; }

} // namespace

NamedState gather_model_state(const dem::Simulation& sim, coupling::TransitionCoupling& c) {
    const dem::Domain& d = *sim.domain();
    const std::vector<std::uint32_t> g = sim.element_global_slots();
    NamedState local = named_state(c), whole;
    for (auto& [name, value] : local) {
        StateValue out = value;
        std::visit(
            [&](auto& v) {
                using V = std::decay_t<decltype(v)>;
                if constexpr (std::is_arithmetic_v<V>) {
                    if (is_sum(name)) {
                        double s = static_cast<double>(v);
                        d.sum_over_processes(std::span<double>(&s, 1));
                        out = static_cast<V>(s);
                    }
                } else {
                    if (v.size() != g.size())
                        throw std::logic_error("decomposed checkpoint: the model's " + name + " is not per element");
                    std::vector<double> rec;
                    for (std::size_t k = 0; k < v.size(); ++k) {
                        rec.push_back(g[k]);
                        rec.push_back(static_cast<double>(v[k]));
                    }
                    const std::vector<double> all = d.gather_to_first(rec);
                    V w(all.size() / 2);
                    for (std::size_t k = 0; 2 * k < all.size(); ++k)
                        w.at(static_cast<std::size_t>(all[2 * k])) = static_cast<typename V::value_type>(all[2 * k + 1]);
                    out = std::move(w);
                }
            },
            value);
        if (d.first()) whole.emplace_back(name, std::move(out));
    }
    return whole;
}

namespace {
template <class Archive>
void write_named(Archive& ar, NamedState& s) {
    for (auto& [name, value] : s) std::visit([&](auto& v) { ar(name, v); }, value);
}

} // namespace

NamedState named_state(dem::Simulation& whole) {
    NamedState s;
    whole.visit_state([&](const char* name, auto& value) { s.emplace_back(name, StateValue(value)); });
    return s;
}

NamedState named_state(coupling::TransitionCoupling& whole) {
    NamedState s;
    whole.visit_state([&](const char* name, auto& value) { s.emplace_back(name, StateValue(value)); });
    return s;
}

void write_decomposed_checkpoint(const std::filesystem::path& file, dem::Simulation& sim, RunCounters& c,
                                 coupling::TransitionCoupling* coupling) {
    NamedState s = sim.gather_whole_state();
    NamedState m = coupling ? gather_model_state(sim, *coupling) : NamedState{};
    if (!sim.domain()->first()) return;
    io::CheckpointWriter w(file);
    serialize_counters(w, c);
    write_named(w, s);
    write_named(w, m);
    w.commit();
}

void take_decomposed_state(const NamedState& sim_state, const NamedState& model_state, dem::Simulation& sim,
                           coupling::TransitionCoupling* coupling) {
    sim.take_whole_state(sim_state);
    if (coupling) take_model_state(model_state, sim, *coupling);
}

void take_model_state(const NamedState& model_state, const dem::Simulation& sim, coupling::TransitionCoupling& c) {
    std::map<std::string, const StateValue*> by_name;
    for (const auto& [name, value] : model_state) by_name[name] = &value;
    const std::vector<std::uint32_t> g = sim.element_global_slots();
    const bool first = sim.domain()->first();
    c.visit_state([&](const char* name_c, auto& value) {
        const std::string name = name_c;
        using V = std::decay_t<decltype(value)>;
        const auto it = by_name.find(name);
        const V* w = it == by_name.end() ? nullptr : std::get_if<V>(it->second);
        if (!w) throw InputError(fmt::format("checkpoint: no {} of its type", name));
        if constexpr (std::is_arithmetic_v<V>) {
            value = is_sum(name) && !first ? V{} : *w;  // a sum: the whole on rank 0
        } else {
            value.resize(g.size());
            for (std::size_t k = 0; k < g.size(); ++k) {
                if (g[k] >= w->size()) throw InputError(fmt::format("checkpoint: {} is not per element", name));
                value[k] = (*w)[g[k]];
            }
        }
    });
    c.state_restored(sim.element_particles());
}

} // namespace shockdem::run
