// A decomposed simulation's checkpoint state (simulation.hpp: gather_whole_state, take_whole_state): the whole model's
// state under visit_state()'s names, as one process holds it, so that one checkpoint file serves any process count.
// Each name has a rule (kind_of): per-element arrays travel by the elements' global slots, the bond list by its
// (first, second) global pairs in one process's order (sorted), the contact lists by first end in the whole list's
// order (a process lists an owned element's pairs in that order: contact_search.hpp, domain.hpp), the accumulated
// sums are summed, the rest is the same on every process. A name without a rule is a logic_error: a new state field
// must say how it is decomposed.
#include "dem/simulation.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

namespace shockdem::dem {
namespace {

enum class Kind { Element, Bond, Candidates, Near, Wall, Sum, Same };

Kind kind_of(const std::string& name) {
    static const std::set<std::string> element = {"contacts/radius_ref", "contacts/x_ref", "contacts/y_ref",
                                                  "contacts/reach", "thermal/volume_ratio_previous"};
    static const std::set<std::string> sum = {"dissipated_total", "piston_work", "piston_power", "broken_bonds",
                                              "model_work",       "thermal_work", "contacts/promoted"};
    static const std::set<std::string> same = {"contacts/travel", "contacts/builds", "contacts/min_reach",
                                               "contacts/slack",  "contacts/far_reach", "box/y_lo",
                                               "box/y_hi",        "time",               "step",
                                               "dt"};
    if (name.rfind("particles/", 0) == 0 || element.count(name)) return Kind::Element;
    if (name.rfind("bonds/", 0) == 0) return Kind::Bond;
    if (name == "contacts/i" || name == "contacts/j") return Kind::Candidates;
    if (name == "contacts/near_i" || name == "contacts/near_j") return Kind::Near;
    if (name == "contacts/wall") return Kind::Wall;
    if (sum.count(name)) return Kind::Sum;
    if (same.count(name)) return Kind::Same;
    throw std::logic_error("Simulation: state field '" + name + "' has no rule for a decomposed checkpoint "
                           "(simulation_whole_state.cpp)");
}

template <class T>
double as_double(T v) {
    return static_cast<double>(v);
}

// Local slot of global slot g (the local slots are in increasing global slot), or npos.
std::size_t slot_of(const std::vector<std::uint32_t>& gid, double g) {
    const auto it = std::lower_bound(gid.begin(), gid.end(), static_cast<std::uint32_t>(g));
    return it != gid.end() && *it == static_cast<std::uint32_t>(g) ? static_cast<std::size_t>(it - gid.begin())
                                                                   : static_cast<std::size_t>(-1);
}
constexpr std::size_t npos = static_cast<std::size_t>(-1);

} // namespace

std::vector<std::uint32_t> Simulation::element_global_slots() const {
    std::vector<std::uint32_t> g;
    if (domain_ == nullptr) {
        g.resize(p_.size());
        std::iota(g.begin(), g.end(), 0u);
        return g;
    }
    const auto& gid = domain_->global_slots();
    for (const std::uint32_t s : owned_slots_) g.push_back(gid[s]);
    return g;
}

Simulation::NamedState Simulation::gather_whole_state() {
    if (domain_ == nullptr) throw std::logic_error("Simulation::gather_whole_state: not a decomposed simulation");
    NamedState local;
    visit_state([&](const char* name, auto& value) { local.emplace_back(name, StateValue(value)); });
    const auto& gid = domain_->global_slots();
    const auto& own = domain_->owned();
    const bool first = domain_->first();
    // The pairs of a list whose first end is owned here, as (first, second) global slots, in list order; on the first
    // process all of them in the whole list's order: by first end, each end's pairs in its list's order (one process
    // holds them all, in that order).
    const auto whole_pairs = [&](const std::vector<std::uint32_t>& I, const std::vector<std::uint32_t>& J) {
        std::vector<double> rec;
        for (std::size_t k = 0; k < I.size(); ++k)
            if (own[I[k]]) {
                rec.push_back(gid[I[k]]);
                rec.push_back(gid[J[k]]);
            }
        const std::vector<double> all = domain_->gather_to_first(rec);
        std::vector<std::size_t> order(all.size() / 2);
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all[2 * a] < all[2 * b]; });
        std::pair<std::vector<std::uint32_t>, std::vector<std::uint32_t>> out;
        for (const std::size_t k : order) {
            out.first.push_back(static_cast<std::uint32_t>(all[2 * k]));
            out.second.push_back(static_cast<std::uint32_t>(all[2 * k + 1]));
        }
        return out;
    };
    std::optional<std::pair<std::vector<std::uint32_t>, std::vector<std::uint32_t>>> candidates, near;
    // The bonds with an owned first end (each bond on one process).
    std::vector<std::size_t> bonds_here;
    for (std::size_t b = 0; b < bonds_.size(); ++b)
        if (own[bonds_.i[b]]) bonds_here.push_back(b);
    NamedState whole;
    for (auto& [name, value] : local) {
        const Kind kind = kind_of(name);
        StateValue out = value;
        std::visit(
            [&](auto& v) {
                using V = std::decay_t<decltype(v)>;
                if constexpr (std::is_arithmetic_v<V>) {
                    if (kind == Kind::Sum) {
                        double s = as_double(v);
                        domain_->sum_over_processes(std::span<double>(&s, 1));
                        out = static_cast<V>(s);
                    } else if (kind != Kind::Same) {
                        throw std::logic_error("Simulation: state field '" + name + "' is a number, not a list");
                    }
                } else {
                    using T = typename V::value_type;
                    std::vector<double> rec;
                    V w;
                    if (kind == Kind::Element) {
                        if (!v.empty() && v.size() != p_.size())
                            throw std::logic_error("Simulation: state field '" + name + "' is not per element");
                        for (std::size_t s = 0; s < v.size(); ++s)
                            if (own[s]) {
                                rec.push_back(gid[s]);
                                rec.push_back(as_double(v[s]));
                            }
                        const std::vector<double> all = domain_->gather_to_first(rec);
                        w.assign(all.size() / 2, T{});
                        for (std::size_t k = 0; 2 * k < all.size(); ++k)
                            w.at(static_cast<std::size_t>(all[2 * k])) = static_cast<T>(all[2 * k + 1]);
                    } else if (kind == Kind::Bond) {
                        if (v.size() != bonds_.size())
                            throw std::logic_error("Simulation: state field '" + name + "' is not per bond");
                        // (bonds/i and bonds/j hold slots: the whole model's are the global ones)
                        const bool ends = name == "bonds/i" || name == "bonds/j";
                        for (const std::size_t b : bonds_here) {
                            rec.push_back(gid[bonds_.i[b]]);
                            rec.push_back(gid[bonds_.j[b]]);
                            rec.push_back(ends ? gid[static_cast<std::size_t>(v[b])] : as_double(v[b]));
                        }
                        const std::vector<double> all = domain_->gather_to_first(rec);
                        std::vector<std::size_t> order(all.size() / 3);
                        std::iota(order.begin(), order.end(), std::size_t{0});
                        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
                            return std::tie(all[3 * a], all[3 * a + 1]) < std::tie(all[3 * b], all[3 * b + 1]);
                        });
                        for (const std::size_t k : order) w.push_back(static_cast<T>(all[3 * k + 2]));
                    } else if (kind == Kind::Candidates || kind == Kind::Near) {
                        auto& lists = kind == Kind::Candidates ? candidates : near;
                        if (!lists)
                            lists = kind == Kind::Candidates ? whole_pairs(contacts_.i, contacts_.j)
                                                             : whole_pairs(contacts_.near_i, contacts_.near_j);
                        const bool second = name.back() == 'j';
                        const auto& src = second ? lists->second : lists->first;
                        w.assign(src.begin(), src.end());
                    } else if (kind == Kind::Wall) {
                        for (const auto e : v)
                            if (own[e]) rec.push_back(gid[e]);
                        std::vector<double> all = domain_->gather_to_first(rec);
                        std::sort(all.begin(), all.end());
                        for (const double g : all) w.push_back(static_cast<T>(g));
                    } else {
                        throw std::logic_error("Simulation: state field '" + name + "' is a list, not a number");
                    }
                    out = std::move(w);
                }
            },
            value);
        if (first) whole.emplace_back(name, std::move(out));
    }
    return whole;
}

void Simulation::take_whole_state(const NamedState& whole) {
    take_whole_fields(whole, false);
    state_restored();
    fill_model_view();  // the element model's view of the restored owned elements
}

Configuration Simulation::configuration_of(const NamedState& whole) const {
    std::map<std::string, const StateValue*> by_name;
    for (const auto& [name, value] : whole) by_name[name] = &value;
    const auto get = [&](const std::string& name, auto& out) {
        using V = std::decay_t<decltype(out)>;
        const auto it = by_name.find(name);
        const V* v = it == by_name.end() ? nullptr : std::get_if<V>(it->second);
        if (!v) throw InputError(fmt::format("whole state: no {} of its type", name));
        out = *v;
    };
    Configuration c;
    Particles& q = c.particles;
    for (auto [name, field] : {std::pair{"particles/x", &q.x}, {"particles/y", &q.y}, {"particles/vx", &q.vx},
                               {"particles/vy", &q.vy}, {"particles/fx", &q.fx}, {"particles/fy", &q.fy},
                               {"particles/mass", &q.mass}, {"particles/cell_area", &q.cell_area},
                               {"particles/radius", &q.radius}, {"particles/radius0", &q.radius0},
                               {"particles/lambda", &q.lambda}, {"particles/temperature", &q.temperature},
                               {"particles/pressure", &q.pressure}, {"particles/thermal_pressure", &q.thermal_pressure},
                               {"particles/dissipated_power", &q.dissipated_power},
                               {"particles/dissipated_energy", &q.dissipated_energy},
                               {"particles/heat_power", &q.heat_power}})
        get(name, *field);
    get("particles/body", q.body);
    get("particles/grain", q.grain);
    get("particles/id", q.id);
    get("bonds/i", c.bonds.i);
    get("bonds/j", c.bonds.j);
    get("bonds/ref_dx", c.bonds.ref_dx);
    get("bonds/ref_dy", c.bonds.ref_dy);
    c.box = box_;
    get("box/y_lo", c.box.y_lo);
    get("box/y_hi", c.box.y_hi);
    c.diameter = diameter_;
    c.thickness = thickness_;
    c.density = density_;
    return c;
}

void Simulation::adopt_whole_state(const NamedState& whole) {
    if (domain_ == nullptr) throw std::logic_error("Simulation::adopt_whole_state: not a decomposed simulation");
    take_whole_fields(whole, true);  // the new owned elements (the domain's local set now)
    bonds_.clear();
    take_ghosts(search_params(true));  // (the first rehalo after a repartition always takes them)
    take_whole_state(whole);
}

void Simulation::take_whole_fields(const NamedState& whole, bool particles_only) {
    if (domain_ == nullptr) throw std::logic_error("Simulation::take_whole_state: not a decomposed simulation");
    std::map<std::string, const StateValue*> by_name;
    for (const auto& [name, value] : whole) by_name[name] = &value;
    const auto& gid = domain_->global_slots();
    const auto& own = domain_->owned();
    const bool first = domain_->first();
    const auto find = [&](const std::string& name) -> const StateValue& {
        const auto it = by_name.find(name);
        if (it == by_name.end()) throw InputError(fmt::format("checkpoint: no {}", name));
        return *it->second;
    };
    std::size_t n_whole = 0;
    if (const auto* x = std::get_if<std::vector<double>>(&find("particles/x"))) n_whole = x->size();
    // The pairs of a whole list with an owned end here (both ends are here: the ghost layer), on the local slots, in the
    // whole list's order.
    const auto local_pairs = [&](const std::string& ni, const std::string& nj) {
        const auto* I = std::get_if<std::vector<std::uint32_t>>(&find(ni));
        const auto* J = std::get_if<std::vector<std::uint32_t>>(&find(nj));
        if (!I || !J || I->size() != J->size()) throw InputError(fmt::format("checkpoint: {} and {} do not pair", ni, nj));
        std::pair<std::vector<std::uint32_t>, std::vector<std::uint32_t>> out;
        for (std::size_t k = 0; k < I->size(); ++k) {
            if ((*I)[k] >= n_whole || (*J)[k] >= n_whole) throw InputError(fmt::format("checkpoint: {} out of range", ni));
            const std::size_t i = slot_of(gid, (*I)[k]), j = slot_of(gid, (*J)[k]);
            const bool mine = (i != npos && own[i]) || (j != npos && own[j]);
            if (!mine) continue;
            if (i == npos || j == npos)
                throw InputError(fmt::format("checkpoint: a pair of {} reaches beyond this process's ghost layer", ni));
            out.first.push_back(static_cast<std::uint32_t>(i));
            out.second.push_back(static_cast<std::uint32_t>(j));
        }
        return out;
    };
    std::optional<std::pair<std::vector<std::uint32_t>, std::vector<std::uint32_t>>> candidates, near;
    visit_state([&](const char* name_c, auto& value) {
        const std::string name = name_c;
        const Kind kind = kind_of(name);
        using V = std::decay_t<decltype(value)>;
        if (kind == Kind::Bond) return;  // the domain's, from the whole state's bonds this simulation was built from
        if (particles_only && name.rfind("particles/", 0) != 0) return;
        const auto* w = std::get_if<V>(&find(name));
        if (!w) throw InputError(fmt::format("checkpoint: {} has another type", name));
        if constexpr (std::is_arithmetic_v<V>) {
            value = kind == Kind::Sum && !first ? V{} : *w;  // a sum: the whole on the first process
        } else {
            if (kind == Kind::Element) {
                if (w->empty()) {
                    value.clear();
                    return;
                }
                if (w->size() != n_whole) throw InputError(fmt::format("checkpoint: {} is not per element", name));
                value.resize(gid.size());
                for (std::size_t s = 0; s < gid.size(); ++s) value[s] = (*w)[gid[s]];
            } else if (kind == Kind::Candidates || kind == Kind::Near) {
                auto& lists = kind == Kind::Candidates ? candidates : near;
                if (!lists)
                    lists = kind == Kind::Candidates ? local_pairs("contacts/i", "contacts/j")
                                                     : local_pairs("contacts/near_i", "contacts/near_j");
                const auto& src = name.back() == 'j' ? lists->second : lists->first;
                value.assign(src.begin(), src.end());
            } else if (kind == Kind::Wall) {
                value.clear();
                for (const auto g : *w) {
                    const std::size_t s = slot_of(gid, static_cast<double>(g));
                    if (s != npos) value.push_back(static_cast<typename V::value_type>(s));
                }
            }
        }
    });
}

} // namespace shockdem::dem
