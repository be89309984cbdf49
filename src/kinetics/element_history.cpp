#include "kinetics/element_history.hpp"

#include "core/error.hpp"

#include <cmath>
#include <fmt/format.h>

namespace shockdem::kinetics {
namespace {

class EventLog final : public BranchEventSink {
public:
    explicit EventLog(std::vector<BranchEvent>& out) : out_(out) {}
    void on_event(const BranchEvent& e) override { out_.push_back(e); }

private:
    std::vector<BranchEvent>& out_;
};

} // namespace

ElementHistoryResult integrate_element_history(const ElementModel& model, std::span<const double> t_s,
                                               std::span<const double> p_Pa, const ElementHistoryOptions& o) {
    if (t_s.size() != p_Pa.size()) throw InputError("pressure history: times and pressures differ in length");
    if (t_s.size() < 2) throw InputError("pressure history: needs at least two points");
    for (std::size_t k = 1; k < t_s.size(); ++k)
        if (!(t_s[k] > t_s[k - 1]))
            throw InputError(fmt::format("pressure history: time must increase (point {} at {} ns follows {} ns)", k + 1,
                                         t_s[k] * 1e9, t_s[k - 1] * 1e9));
    const double span = t_s.back() - t_s.front();
    const double dt_max = o.dt_s > 0.0 ? o.dt_s : span / 1000.0;
    if (!std::isfinite(o.heating_W_kg)) throw InputError("element: heating power must be finite");

    const double d[1] = {o.diameter_m};
    KineticsEngine engine(model, d, o.settings, 1, t_s.front());
    std::vector<double> lambda(1, o.lambda0.value_or(engine.initial_lambda()));  // the element's product fraction
    engine.set_state(0, o.dT_irr0_K);

    ElementHistoryResult r;
    EventLog log(r.events);
    const auto sample = [&](double t, double p) {
        const double lam = lambda[0], dT = engine.dT_irr()[0];
        const double T = model.temperature(p, lam, dT);
        r.samples.push_back({t, p, T, model.gibbs_difference(p, T), lam, dT, engine.branch()[0]});
    };
    // The branch at the start: what dG says there.
    {
        const double p = p_Pa[0];
        const double dG = model.driving_force(p, lambda[0], engine.dT_irr()[0]);
        const double T = model.temperature(p, lambda[0], engine.dT_irr()[0]);
        r.samples.push_back({t_s[0], p, T, dG, lambda[0], engine.dT_irr()[0], model.classify(dG)});
    }
    const double q[1] = {o.heating_W_kg};
    for (std::size_t k = 0; k + 1 < t_s.size(); ++k) {
        const double seg = t_s[k + 1] - t_s[k];
        const auto n = static_cast<long>(std::ceil(seg / dt_max - 1e-9));
        const long steps = n < 1 ? 1 : n;
        for (long j = 0; j < steps; ++j) {
            // Step ends as fractions of the segment, so the last one lands exactly on the knot.
            const double ta = j == 0 ? t_s[k] : t_s[k] + seg * static_cast<double>(j) / static_cast<double>(steps);
            const double tb = j + 1 == steps ? t_s[k + 1] : t_s[k] + seg * static_cast<double>(j + 1) / static_cast<double>(steps);
            const double fa = (ta - t_s[k]) / seg, fb = (tb - t_s[k]) / seg;
            const double p0[1] = {p_Pa[k] + fa * (p_Pa[k + 1] - p_Pa[k])};
            const double p1[1] = {j + 1 == steps ? p_Pa[k + 1] : p_Pa[k] + fb * (p_Pa[k + 1] - p_Pa[k])};
            // engine.time() is ta up to round-off; the step length is taken from the engine's clock so the
            // step ends exactly at tb.
            engine.advance(tb - engine.time(), {p0, p1, q}, lambda, &log);
            sample(tb, p1[0]);
        }
    }
    r.stats = engine.totals();
    return r;
}

} // namespace shockdem::kinetics
