// shockdem hugoniot <deck> --speeds ...: one impact per speed, each analysed for its wave fronts (speeds by a
// linear fit over time) and plateau states; one row per speed.
#include "analysis/hugoniot.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "io/deck.hpp"
#include "io/table.hpp"
#include "run/runner.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <iostream>

namespace shockdem::cli {
namespace {

struct HugoniotArgs {
    std::string deck;
    std::string speeds;
    std::string format = "human";
    std::vector<std::string> sets;
    bool quiet = false;
};

double parse_speed(const std::string& s) {
    double v = 0;
    const auto* end = s.data() + s.size();
    const auto r = std::from_chars(s.data(), end, v);
    if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v))
        throw InputError(fmt::format("--speeds: '{}' is not a number (speeds are in m/s)", s));
    if (v <= 0) throw InputError(fmt::format("--speeds: impact speed must be positive, got {} m/s", v));
    return v;
}

// "200,400,600" or "from:to:step" (inclusive of `to` within round-off), in m/s.
std::vector<double> parse_speed_list(const std::string& text) {
    std::vector<double> out;
    if (text.find(':') != std::string::npos) {
        std::vector<std::string> parts;
        std::size_t p = 0;
        for (;;) {
            const auto c = text.find(':', p);
            parts.push_back(text.substr(p, c == std::string::npos ? std::string::npos : c - p));
            if (c == std::string::npos) break;
            p = c + 1;
        }
        if (parts.size() != 3) throw InputError(fmt::format("--speeds: '{}': a range is from:to:step", text));
        const double a = parse_speed(parts[0]), b = parse_speed(parts[1]), s = parse_speed(parts[2]);
        if (b < a) throw InputError(fmt::format("--speeds: '{}': 'to' is below 'from'", text));
        const auto n = static_cast<long long>(std::floor((b - a) / s + 1e-9));
        if (n > 1000) throw InputError(fmt::format("--speeds: '{}' gives {} impacts (at most 1000)", text, n + 1));
        for (long long k = 0; k <= n; ++k) out.push_back(a + static_cast<double>(k) * s);
    } else {
        std::size_t p = 0;
        for (;;) {
            const auto c = text.find(',', p);
            out.push_back(parse_speed(text.substr(p, c == std::string::npos ? std::string::npos : c - p)));
            if (c == std::string::npos) break;
            p = c + 1;
        }
    }
    return out;
}

void hugoniot_command(const HugoniotArgs& a) {
    const auto speeds = parse_speed_list(a.speeds);
    const io::TableFormat format = io::parse_table_format(a.format);
    struct Row {
        double speed;
        analysis::ShockMeasurement m;
    };
    std::vector<Row> rows;
    std::size_t max_waves = 0;
    for (double v : speeds) {
        auto sets = a.sets;
        sets.push_back(fmt::format("geometry.impact_speed={} m/s", v));
        const io::Deck deck = io::load_deck(a.deck, sets);
        run::RunOptions opt;  // in memory: no files
        opt.quiet = a.quiet;
        const run::RunResult r = run::run_deck(deck, opt);
        analysis::ShockOptions so;
        so.rho0_kg_m3 = r.rho0_kg_m3;
        so.t_min_s = 0.1 * deck.run.end_time_s;
        rows.push_back({v, analysis::measure_shock(r.analysed_profiles, so)});
        max_waves = std::max(max_waves, rows.back().m.waves.size());
        if (!rows.back().m.note.empty()) std::cerr << fmt::format("hugoniot: {} m/s: {}\n", v, rows.back().m.note);
    }
    std::vector<std::string> cols = {"impact_m_s", "waves", "up_km_s", "sigma_xx_GPa", "v_over_v0", "us_km_s"};
    for (std::size_t k = 1; k <= max_waves; ++k)
        for (const char* c : {"us_km_s", "up_km_s", "sigma_xx_GPa", "v_over_v0"}) cols.push_back(fmt::format("w{}_{}", k, c));
    io::Table t(cols);
    for (const auto& r : rows) {
        std::vector<std::string> cells = {io::format_number(r.speed), std::to_string(r.m.waves.size())};
        auto add_state = [&](const analysis::WaveState& s, bool us_first) {
            if (us_first) cells.push_back(io::format_number(s.us_m_s * 1e-3));
            cells.push_back(io::format_number(s.up_m_s * 1e-3));
            cells.push_back(io::format_number(s.sigma_xx_Pa * 1e-9));
            cells.push_back(io::format_number(s.v_over_v0));
            if (!us_first) cells.push_back(io::format_number(s.us_m_s * 1e-3));
        };
        if (r.m.waves.empty())
            for (int k = 0; k < 4; ++k) cells.push_back("nan");
        else
            add_state(r.m.final_state, false);
        for (std::size_t k = 0; k < max_waves; ++k) {
            if (k < r.m.waves.size()) add_state(r.m.waves[k], true);
            else
                for (int q = 0; q < 4; ++q) cells.push_back("");
        }
        t.add_row(std::move(cells));
    }
    t.print(std::cout, format);
}

} // namespace

void add_hugoniot_command(CLI::App& app, CliState& state) {
    auto a = std::make_shared<HugoniotArgs>();
    auto* c = app.add_subcommand("hugoniot", "one impact per speed from a flyer-plate deck; prints the shock states "
                                             "(final state behind all waves, then each wave)");
    c->add_option("deck", a->deck, "the deck (its geometry.impact_speed is replaced by each speed)")->required();
    c->add_option("--speeds", a->speeds, "impact speeds in m/s: comma-separated (200,400) or from:to:step (100:600:100)")
        ->required();
    c->add_option("--format", a->format, "human (aligned table) or csv")->check(CLI::IsMember({"human", "csv"}));
    c->add_option("--set", a->sets, "override a deck key for every run (repeatable, one key=value each)")
        ->allow_extra_args(false);
    c->add_flag("--quiet", a->quiet, "no progress lines on stderr");
    c->callback([a, &state] {
        hugoniot_command(*a);
        state.exit_code = 0;
    });
}

} // namespace shockdem::cli
