#include "run/load_balance.hpp"

#include "core/error.hpp"
#include "ranks/ranks.hpp"
#include "run/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace shockdem::run {
namespace {

using NamedState = dem::Simulation::NamedState;
using StateValue = dem::Simulation::StateValue;

// A named state as bytes (this process's memory layout: it only travels between ranks of one launch).
void put(std::string& out, const void* p, std::size_t n) {
    if (n > 0) out.append(static_cast<const char*>(p), n);  // (an empty vector's data may be null)
}

void pack(const NamedState& s, std::string& out) {
    const std::uint64_t count = s.size();
    put(out, &count, sizeof count);
    for (const auto& [name, value] : s) {
        const std::uint64_t len = name.size(), kind = value.index();
        put(out, &len, sizeof len);
        out.append(name);
        put(out, &kind, sizeof kind);
        std::visit(
            [&](const auto& v) {
                using V = std::decay_t<decltype(v)>;
                if constexpr (std::is_arithmetic_v<V>) {
                    put(out, &v, sizeof v);
                } else {
                    const std::uint64_t n = v.size();
                    put(out, &n, sizeof n);
                    put(out, v.data(), n * sizeof(typename V::value_type));
                }
            },
            value);
    }
}

class Reader {
public:
    explicit Reader(const std::string& b) : b_(b) {}
    void get(void* p, std::size_t n) {
        if (at_ + n > b_.size()) throw std::logic_error("load balance: a truncated state");
        if (n > 0) std::memcpy(p, b_.data() + at_, n);
        at_ += n;
    }
    template <class T>
    T get() {
        T v;
        get(&v, sizeof v);
        return v;
    }

private:
    const std::string& b_;
    std::size_t at_ = 0;
};

// The variant alternative `kind` read from r into v.
template <std::size_t K = 0>
void read_value(Reader& r, std::size_t kind, StateValue& v) {
    if constexpr (K < std::variant_size_v<StateValue>) {
        if (kind != K) return read_value<K + 1>(r, kind, v);
        using V = std::variant_alternative_t<K, StateValue>;
        if constexpr (std::is_arithmetic_v<V>) {
            v = r.get<V>();
        } else {
            V out(r.get<std::uint64_t>());
            r.get(out.data(), out.size() * sizeof(typename V::value_type));
            v = std::move(out);
        }
    } else {
        throw std::logic_error("load balance: an unknown value type");
    }
}

void unpack(Reader& r, NamedState& s) {
    s.clear();
    const auto count = r.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < count; ++k) {
        std::string name(r.get<std::uint64_t>(), '\0');
        r.get(name.data(), name.size());
        StateValue v;
        read_value(r, r.get<std::uint64_t>(), v);
        s.emplace_back(std::move(name), std::move(v));
    }
}

} // namespace

BalanceLook look_at_balance(const BuiltSimulation& b, double my_busy_s, double weight) {
    BalanceLook look;
    look.weight = weight;
    if (!b.domain) return look;
    const dem::Particles& v = b.sim->element_particles();  // the owned elements
    double n1 = 0.0;
    for (const double l : v.lambda) n1 += l > 0.0 ? 1.0 : 0.0;
    const double n0 = static_cast<double>(v.size()) - n1, t = my_busy_s;
    // max t; sums for the mean and the least-squares fit t = a n0 + b n1 (normal equations).
    double mx = t;
    b.domain->max_over_processes(std::span<double>(&mx, 1));
    double s[6] = {t, n0 * n0, n0 * n1, n1 * n1, n0 * t, n1 * t};
    b.domain->sum_over_processes(s);
    const double mean = s[0] / b.domain->ranks();
    look.imbalance = mean > 0.0 ? mx / mean : 1.0;
    look.lost_s = mx - mean;
    const double det = s[1] * s[3] - s[2] * s[2];
    if (std::abs(det) > 1e-9 * s[1] * s[3]) {
        const double a = (s[4] * s[3] - s[5] * s[2]) / det, c = (s[1] * s[5] - s[2] * s[4]) / det;
        if (a > 0.0 && c > 0.0) look.weight = std::clamp(c / a, 1.0, 100.0);
    }
    return look;
}

void rebalance(BuiltSimulation& b, const io::Deck& deck, double w) {
    if (!b.domain) return;
    dem::Simulation& sim = *b.sim;
    NamedState s = sim.gather_whole_state();
    NamedState m = b.coupling ? gather_model_state(sim, *b.coupling) : NamedState{};
    std::string bytes;
    if (b.domain->first()) {
        pack(s, bytes);
        pack(m, bytes);
    }
    ranks::broadcast_from_root(bytes);
    Reader r(bytes);
    unpack(r, s);
    unpack(r, m);
    const dem::Configuration whole = sim.configuration_of(s);
    std::vector<double> weight(whole.particles.size());
    for (std::size_t i = 0; i < weight.size(); ++i) weight[i] = whole.particles.lambda[i] > 0.0 ? w : 1.0;
    b.domain->repartition(whole, weight);
    sim.adopt_whole_state(s);
    if (b.coupling) {
        auto c = std::make_unique<coupling::TransitionCoupling>(deck.material.data.material, transition_params(deck),
                                                                sim.element_particles());
        take_model_state(m, sim, *c);
        sim.set_element_model(c.get());
        b.coupling = std::move(c);
    }
}

} // namespace shockdem::run
