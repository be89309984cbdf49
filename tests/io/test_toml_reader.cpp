#include "core/error.hpp"
#include "io/toml_reader.hpp"

#include <catch2/catch.hpp>

using namespace shockdem;
using units::Dimension;

namespace {
std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}
} // namespace

TEST_CASE("quantities are read with units, as strings or {value, source}", "[io][toml]") {
    auto doc = io::TomlDocument::parse_string("[a]\np = \"2 GPa\"\nq = { value = \"3 J/g\", source = \"book\" }\nn = 4.5\n", "t.toml");
    const auto a = doc.root().require_table("a");
    CHECK(a.quantity("p", Dimension::Pressure) == 2e9);
    CHECK(a.quantity("q", Dimension::SpecificEnergy) == 3e3);
    CHECK(a.source_of("q") == "book");
    CHECK(a.quantity("n", Dimension::Dimensionless) == 4.5);
    CHECK_NOTHROW(doc.reject_unknown_keys());
}

TEST_CASE("an unread key is reported with file, line, column and dotted name", "[io][toml]") {
    auto doc = io::TomlDocument::parse_string("[a]\np = \"2 GPa\"\n\n[b]\nx = 1\n", "deck.toml");
    (void)doc.root().require_table("a").quantity("p", Dimension::Pressure);
    const auto msg = error_of([&] { doc.reject_unknown_keys(); });
    CHECK(msg == "deck.toml:4:2: unknown key 'b'");  // toml++ points at the key inside [b]
}

TEST_CASE("malformed TOML names the file and line", "[io][toml]") {
    const auto msg = error_of([] { (void)io::TomlDocument::parse_string("a = \n", "bad.toml"); });
    CHECK_THAT(msg, Catch::StartsWith("bad.toml:1:"));
    CHECK_THAT(msg, Catch::Contains("malformed TOML"));
}

TEST_CASE("a number without a unit for a dimensional key is rejected at its line", "[io][toml]") {
    auto doc = io::TomlDocument::parse_string("\n\np = 2\n", "u.toml");
    const auto msg = error_of([&] { (void)doc.root().quantity("p", Dimension::Pressure); });
    CHECK_THAT(msg, Catch::StartsWith("u.toml:3:5: key 'p'"));
    CHECK_THAT(msg, Catch::Contains("has no unit"));
}

TEST_CASE("missing file is an InputError naming it", "[io][toml]") {
    const auto msg = error_of([] { (void)io::TomlDocument::parse_file("/nonexistent/x.toml"); });
    CHECK(msg == "/nonexistent/x.toml: cannot open file for reading");
}
