#pragma once
// Strict reading of TOML input (material files, decks). Every value is read through a TomlTable, which
// records the key as used; TomlDocument::reject_unknown_keys() then names the first key nobody read, with
// file:line:column, so a misspelt key is an error instead of a silently ignored default.
//
// Quantities with dimensions are written as strings with units ("166 GPa"), or as an inline table
// { value = "166 GPa", source = "..." } when the number's provenance is recorded next to it.
#include "core/units.hpp"

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
class node;
}
} // namespace toml

namespace shockdem::io {

class TomlDocument;

class TomlTable {
public:
    // Sub-table `key`; nullopt if absent. Throws if present but not a table.
    std::optional<TomlTable> table(std::string_view key) const;
    TomlTable require_table(std::string_view key) const;
    bool has(std::string_view key) const;
    std::vector<std::string> keys() const;

    // Required/optional dimensional quantity in SI.
    double quantity(std::string_view key, units::Dimension d) const;
    std::optional<double> optional_quantity(std::string_view key, units::Dimension d) const;
    // The `source` of a quantity written as { value = ..., source = ... }; empty if none.
    std::string source_of(std::string_view key) const;

    std::string string(std::string_view key) const;
    std::optional<std::string> optional_string(std::string_view key) const;
    long long integer(std::string_view key) const;
    std::optional<long long> optional_integer(std::string_view key) const;
    std::optional<bool> optional_boolean(std::string_view key) const;

    // "file:line:col: key 'a.b.key'" for messages about a key that exists; "file: key 'a.b.key'" otherwise.
    std::string where(std::string_view key) const;
    const std::string& path() const { return prefix_; }

private:
    friend class TomlDocument;
    TomlTable(const TomlDocument* doc, const toml::table* t, std::string prefix) : doc_(doc), t_(t), prefix_(std::move(prefix)) {}
    const toml::node* node(std::string_view key) const;  // marks the key used
    std::string dotted(std::string_view key) const;
    std::string missing(std::string_view key, std::string_view what) const;  // message, with a did-you-mean
    std::string where_node(const toml::node& n, std::string_view key) const;

    const TomlDocument* doc_;
    const toml::table* t_;
    std::string prefix_;
};

class TomlDocument {
public:
    // Throws InputError "<file>: cannot read ..." or "<file>:<line>:<col>: <parse error>".
    static TomlDocument parse_file(const std::filesystem::path& file);
    static TomlDocument parse_string(std::string_view text, std::string display_name);
    ~TomlDocument();
    TomlDocument(TomlDocument&&) noexcept;
    TomlDocument& operator=(TomlDocument&&) noexcept;

    TomlTable root() const;
    const std::string& file_name() const { return name_; }
    // Throws InputError naming the first key (in file order) that no reader used.
    void reject_unknown_keys() const;
    // Command-line override (`shockdem run --set a.b.key=value`): replaces or adds the value at a dotted key,
    // before anything reads it. `value` is parsed as a TOML value; if it is not one it is taken as a string, so
    // `--set geometry.element_diameter=9um` works without shell quoting. Messages about that key then name
    // `origin` (e.g. "--set geometry.element_diameter=9um") instead of file:line:col.
    void set_override(std::string_view dotted_key, std::string_view value, const std::string& origin);
    // "file:line:col: key 'a.b'" for a dotted key (its --set origin if overridden; "file: key 'a.b'" if absent).
    std::string where(std::string_view dotted_key) const;
    // Every leaf value as "a.b.key = <TOML value>", sorted, skipping keys in `exclude` and the `source` member
    // of {value, source} quantities (provenance, not a value): the document's content independent of layout,
    // comments and key order.
    std::vector<std::string> normalised_lines(const std::set<std::string>& exclude) const;

private:
    friend class TomlTable;
    TomlDocument() = default;
    std::string name_;
    std::unique_ptr<toml::table> root_;
    mutable std::set<std::string> used_;  // dotted keys that were read
    std::map<std::string, std::string> overrides_;  // dotted key -> origin of a command-line override
};

} // namespace shockdem::io
