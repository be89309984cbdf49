// Deterministic mutation fuzz of the deck and material readers (issue 10): a fixed seed turns a small valid
// deck and the shipped material file into a few hundred mutants (a number replaced by an extreme value, a unit
// swapped, a line deleted or duplicated, a string or boolean changed, a table inserted, a byte changed, the
// file truncated) and runs shockdem on each. Whatever the mutant, shockdem must end by itself with exit 0, 1
// or 2 (no signal, no hang), print at most its one error line on stderr, and never print NaN or inf.
// A failing mutant is written to the scratch directory and its text shown, so it can be added to the corpus.
#include "run_cli.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <random>
#include <regex>
#include <string>
#include <vector>

using shockdem::test::count_lines;
using shockdem::test::has_non_finite_word;
using shockdem::test::run_shockdem_within;
using shockdem::test::slurp;
namespace fs = std::filesystem;

namespace {

const std::string kSource = SHOCKDEM_SOURCE_DIR;
// Command lines and file names are built with fmt::format: GCC 12 inlines "literal" + std::string temporaries
// into a memcpy it then flags under -Wrestrict (a false positive of that version's string code).
constexpr std::uint64_t kSeed = 20261215;

// A valid deck that runs in ~0.05 s: 46 elements, 67 steps.
std::string base_deck() {
    return "title = \"fuzz base\"\n[material]\nfile = \"" + kSource +
           "/materials/iron.toml\"\nphase = \"alpha\"\ntransition = false\n[geometry]\nsetup = \"flyer_plate\"\n"
           "element_diameter = \"9 um\"\nthickness = \"9 um\"\nlattice_angle_deg = 30\nwidth = \"27 um\"\n"
           "flyer_length = \"60 um\"\ntarget_length = \"90 um\"\nimpact_speed = \"500 m/s\"\n[bond_law]\n"
           "model = \"uniaxial_tabulated\"\ncalibration = \"rows_along_y\"\ndamping_ratio = 0.1\n[run]\n"
           "end_time = \"10 ns\"\ncourant = 0.1\nsnapshot_interval = \"5 ns\"\ntimeseries_every = 50\n"
           "checkpoint_every = 20\nprofile_bin = \"27 um\"\n";
}

// Extreme and ordinary replacement numbers. No value here makes a valid run long: end times stay in ns and
// snapshot counts small (a long valid run would read as a hang).
const std::vector<std::string> kNumbers = {"0",    "-1",       "-0",     "1e308", "-1e308", "1e-308", "5e-324",
                                           "nan",  "inf",      "-inf",   "99999999999999999999", "9223372036854775807",
                                           "1e300", "0.5",     "3",      "60",    "2.5e-7", "0x1F",   "1_000"};
const std::vector<std::string> kUnits = {"um", "nm", "mm", "cm", "m", "ns", "ps", "GPa", "Mbar", "Pa", "m/s", "km/s",
                                         "K", "J/g", "kJ/g", "J/(g*K)", "g/cm^3", "kg/m3", "W/(m*K)", "", "furlong"};
const std::vector<std::string> kStrings = {"rigid_wall", "piston", "mirror", "wall", "murnaghan_hydrostatic",
                                           "bond_along_x", "epsilon", "", "d_over_vm", "x", "alpha", "cvode"};
const std::vector<std::string> kInserts = {
    "[transition]", "transition = true", "[boundary]\nleft = \"piston\"\npiston_speed = \"300 m/s\"",
    "kinetics_order = 2", "tau = \"1 ns\"", "break_strain = 0.01", "[boundary]\nleft = \"wall\"\nwall = \"mirror\"",
    "[run]", "x = [1, 2, 3]", "value = { value = \"1 GPa\", source = \"s\" }", "courant = 0.5", "\"quoted key\" = 1"};

class Mutator {
public:
    explicit Mutator(std::uint64_t seed) : rng_(seed) {}
    std::size_t pick(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng_() % n); }

    std::string mutate(std::string text) {
        switch (pick(9)) {
        case 0: case 1: return replace_match(text, std::regex(R"([-+]?\d+(\.\d+)?([eE][-+]?\d+)?)"), kNumbers);
        case 2: return replace_match(text, std::regex(R"(\b(um|mm|nm|ns|us|GPa|m/s|K|J/g|J/\(g\*K\)|g/cm\^3|W/\(m\*K\)|km/s)\b)"), kUnits);
        case 3: return replace_match(text, std::regex(R"("[a-z_]+")"), quoted(kStrings));
        case 4: return edit_line(text, false);
        case 5: return edit_line(text, true);
        case 6: return insert_line(text);
        case 7: {
            if (text.empty()) return text;
            text[pick(text.size())] = " =\"[]{}.,#\n\\x0e"[pick(14)];
            return text;
        }
        default: {
            if (text.find("false") != std::string::npos && pick(2)) return text.replace(text.find("false"), 5, "true");
            return text.substr(0, pick(text.size() + 1));
        }
        }
    }

private:
    static std::vector<std::string> quoted(const std::vector<std::string>& v) {
        std::vector<std::string> out;
        for (const auto& s : v) out.push_back("\"" + s + "\"");
        return out;
    }
    std::string replace_match(const std::string& text, const std::regex& re, const std::vector<std::string>& with) {
        std::vector<std::pair<std::size_t, std::size_t>> hits;
        for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
            hits.emplace_back(static_cast<std::size_t>(it->position()), static_cast<std::size_t>(it->length()));
        if (hits.empty()) return text;
        const auto [pos, len] = hits[pick(hits.size())];
        return text.substr(0, pos) + with[pick(with.size())] + text.substr(pos + len);
    }
    std::vector<std::string> lines(const std::string& text) {
        std::vector<std::string> out;
        std::size_t p = 0;
        while (p <= text.size()) {
            const auto nl = text.find('\n', p);
            out.push_back(text.substr(p, nl == std::string::npos ? std::string::npos : nl - p));
            if (nl == std::string::npos) break;
            p = nl + 1;
        }
        return out;
    }
    static std::string join(const std::vector<std::string>& l) {
        std::string s;
        for (std::size_t i = 0; i < l.size(); ++i) s += l[i] + (i + 1 < l.size() ? "\n" : "");
        return s;
    }
    std::string edit_line(const std::string& text, bool duplicate) {
        auto l = lines(text);
        const std::size_t i = pick(l.size());
        if (duplicate) l.insert(l.begin() + static_cast<long>(i), l[i]);
        else l.erase(l.begin() + static_cast<long>(i));
        return join(l);
    }
    std::string insert_line(const std::string& text) {
        auto l = lines(text);
        l.insert(l.begin() + static_cast<long>(pick(l.size() + 1)), kInserts[pick(kInserts.size())]);
        return join(l);
    }
    std::mt19937_64 rng_;
};

// The contract for any input; returns false (with the details in the test log) when it is broken.
void check_contract(const std::string& what, const fs::path& file, const std::string& text,
                    const shockdem::test::CliResult& r) {
    INFO(what << " on mutant " << file.string() << ":\n" << text << "\n--- stderr:\n" << r.err << "--- stdout:\n" << r.out);
    const bool ok_code = r.exit_code == 0 || r.exit_code == 1 || r.exit_code == 2;
    CHECK(ok_code);
    if (r.exit_code != 0) CHECK(count_lines(r.err) == 1);
    else CHECK(count_lines(r.err) == 0);
    CHECK_FALSE(has_non_finite_word(r.out));
    if (!ok_code || (r.exit_code != 0 && count_lines(r.err) != 1) || has_non_finite_word(r.out))
        std::ofstream(file.string() + ".failed") << text;
}

} // namespace

TEST_CASE("fuzz: 200 mutated decks end with exit 0, 1 or 2 and one clean line", "[cli][fuzz]") {
    const auto dir = shockdem::test::scratch_dir("fuzz", "decks");
    Mutator m(kSeed);
    const std::string base = base_deck();
    // The base deck itself must run: the mutants are mutants of a working input.
    {
        std::ofstream(dir / "base.toml") << base;
        const auto r =
            run_shockdem_within(fmt::format("run {} --quiet --out {}", (dir / "base.toml").string(), (dir / "o").string()), 60);
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
    }
    int exits[3] = {0, 0, 0};
    for (int k = 0; k < 200; ++k) {
        std::string text = m.mutate(base);
        if (m.pick(3) == 0) text = m.mutate(text);
        const auto file = dir / fmt::format("deck_{}.toml", k);
        const auto out = dir / fmt::format("o{}", k);
        std::ofstream(file) << text;
        // --max-memory: a mutant that builds millions of elements is refused (exit 2) on any machine, not run.
        const auto r = run_shockdem_within(
            fmt::format("run {} --quiet --max-memory 2GiB --out {}", file.string(), out.string()), 60);
        check_contract("run", file, text, r);
        if (r.exit_code >= 0 && r.exit_code <= 2) ++exits[r.exit_code];
        fs::remove_all(out);
    }
    // The mutants must exercise both paths: some still run, most are rejected.
    CHECK(exits[0] >= 10);
    CHECK(exits[2] >= 100);
}

TEST_CASE("fuzz: 150 mutated material files end with exit 0, 1 or 2 and one clean line", "[cli][fuzz]") {
    const auto dir = shockdem::test::scratch_dir("fuzz", "materials");
    Mutator m(kSeed + 1);
    const std::string base = slurp(kSource + "/materials/iron.toml");
    int exits[3] = {0, 0, 0};
    for (int k = 0; k < 150; ++k) {
        std::string text = m.mutate(base);
        if (m.pick(3) == 0) text = m.mutate(text);
        const auto file = dir / fmt::format("material_{}.toml", k);
        std::ofstream(file) << text;
        const auto r = run_shockdem_within(fmt::format("thermo point --p 20 --T 400 --material {}", file.string()), 60);
        check_contract("thermo point", file, text, r);
        if (r.exit_code >= 0 && r.exit_code <= 2) ++exits[r.exit_code];
    }
    CHECK(exits[0] >= 10);
    CHECK(exits[2] >= 50);
}
