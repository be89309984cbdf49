#pragma once
// Runs the built shockdem binary and captures stdout, stderr and the exit code (tests of the CLI contract).
#include <catch2/catch.hpp>

#include <array>
#include <cctype>
#include <cstdlib>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace shockdem::test {

struct CliResult {
    int exit_code = -1;
    std::string out, err;
};

inline std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

inline CliResult run_shockdem_prefixed(const std::string& prefix, const std::string& args) {
    char out_name[] = "/tmp/shockdem_cli_out_XXXXXX";
    char err_name[] = "/tmp/shockdem_cli_err_XXXXXX";
    close(mkstemp(out_name));
    close(mkstemp(err_name));
    const std::string cmd = prefix + "'" + SHOCKDEM_BINARY + "' " + args + " >" + out_name + " 2>" + err_name;
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out_name);
    r.err = slurp(err_name);
    std::remove(out_name);
    std::remove(err_name);
    return r;
}

inline CliResult run_shockdem(const std::string& args) { return run_shockdem_prefixed("", args); }

// Whether `text` holds a printed non-finite number: nan, inf or infinity as a word (any case, any sign).
inline bool has_non_finite_word(const std::string& text) {
    auto word_char = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    std::string low(text);
    for (char& c : low) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (const std::string w : {"nan", "inf", "infinity"}) {
        for (auto pos = low.find(w); pos != std::string::npos; pos = low.find(w, pos + 1)) {
            const bool left = pos == 0 || !word_char(low[pos - 1]);
            const bool right = pos + w.size() >= low.size() || !word_char(low[pos + w.size()]);
            if (left && right) return true;
        }
    }
    return false;
}

// run_shockdem under `timeout -s KILL <seconds>`: a hang shows as exit code 137 instead of a stuck test.
inline CliResult run_shockdem_within(const std::string& args, int seconds) {
    return run_shockdem_prefixed("timeout -s KILL " + std::to_string(seconds) + " ", args);
}

inline int count_lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

// The bad-input contract: exit code 2, exactly one line on stderr containing `fragment`, nothing on stdout.
inline void expect_input_error(const std::string& args, const std::string& fragment) {
    INFO("shockdem " << args);
    const auto r = run_shockdem(args);
    CHECK(r.exit_code == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK_THAT(r.err, Catch::Contains(fragment));
    CHECK(r.out.empty());
}

// A fresh, empty scratch directory <tmp>/shockdem_<suite>_<pid>/<name> (per process, so parallel ctest runs of
// different test cases do not share one).
inline std::filesystem::path scratch_dir(const std::string& suite, const std::string& name) {
    const auto d = std::filesystem::temp_directory_path() / ("shockdem_" + suite + "_" + std::to_string(::getpid())) / name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

} // namespace shockdem::test
