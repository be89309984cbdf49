// The bad-input corpus (tests/cli/bad_inputs.tsv): every line is a bad input with the exit code and the culprit
// its one stderr line must name. The table is the record of what careless and hostile input was tried; adding a
// case is adding a line.
#include "run_cli.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using shockdem::test::count_lines;
using shockdem::test::has_non_finite_word;
using shockdem::test::run_shockdem_within;
using shockdem::test::slurp;
namespace fs = std::filesystem;

namespace {

const std::string kSource = SHOCKDEM_SOURCE_DIR;
const std::string kSmall = "--set geometry.flyer_length=200um --set geometry.target_length=400um --set run.end_time=20ns "
                           "--set run.snapshot_interval=10ns --quiet";

struct Entry {
    int line = 0;
    int exit_code = 0;
    std::string culprit, edit, args;
};

std::vector<std::string> split_tabs(const std::string& s) {
    std::vector<std::string> out;
    std::size_t p = 0;
    for (;;) {
        const auto t = s.find('\t', p);
        out.push_back(s.substr(p, t == std::string::npos ? std::string::npos : t - p));
        if (t == std::string::npos) return out;
        p = t + 1;
    }
}

std::vector<Entry> read_corpus() {
    std::ifstream in(kSource + "/tests/cli/bad_inputs.tsv");
    REQUIRE(in);
    std::vector<Entry> out;
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        if (line.empty() || line[0] == '#') continue;
        const auto f = split_tabs(line);
        INFO("bad_inputs.tsv:" << n << ": " << line);
        REQUIRE(f.size() == 4);
        out.push_back({n, std::stoi(f[0]), f[1], f[2], f[3]});
    }
    return out;
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
    for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
}

// Applies "mat:FROM=>TO" or "deck:FROM=>TO" to a copy of the shipped file; returns its path.
std::string edited_file(const Entry& e, const fs::path& dir) {
    const auto colon = e.edit.find(':'), arrow = e.edit.find("=>");
    REQUIRE(colon != std::string::npos);
    REQUIRE(arrow != std::string::npos);
    const std::string kind = e.edit.substr(0, colon);
    const std::string from = e.edit.substr(colon + 1, arrow - colon - 1), to = e.edit.substr(arrow + 2);
    REQUIRE((kind == "mat" || kind == "deck"));
    std::string text = slurp(kSource + (kind == "mat" ? "/materials/iron.toml" : "/cases/flyer_alpha.toml"));
    if (kind == "deck") replace_all(text, "../materials/iron.toml", kSource + "/materials/iron.toml");
    const auto pos = text.find(from);
    REQUIRE(pos != std::string::npos);
    text.replace(pos, from.size(), to);
    const auto file = dir / ("line" + std::to_string(e.line) + ".toml");
    std::ofstream(file) << text;
    return file.string();
}

} // namespace

TEST_CASE("bad-input corpus: each line exits as stated with one stderr line naming the culprit", "[cli][corpus]") {
    const auto entries = read_corpus();
    REQUIRE(entries.size() >= 60);
    const auto dir = shockdem::test::scratch_dir("corpus", "files");
    for (const auto& e : entries) {
        std::string args = e.args;
        if (e.edit != "-") replace_all(args, "@FILE@", edited_file(e, dir));
        replace_all(args, "@SRC@", kSource);
        replace_all(args, "@TMP@", dir.string());
        replace_all(args, "@SMALL@", kSmall);
        INFO("bad_inputs.tsv:" << e.line << ": shockdem " << args);
        const auto r = run_shockdem_within(args, 60);
        INFO("stderr: " << r.err);
        CHECK(r.exit_code == e.exit_code);
        CHECK(count_lines(r.err) == 1);
        CHECK_THAT(r.err, Catch::Contains(e.culprit));
        CHECK_FALSE(has_non_finite_word(r.out));
        if (e.exit_code == 2) CHECK(r.out.empty());
    }
}
