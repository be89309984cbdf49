#include "io/toml_reader.hpp"

#include "core/error.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <fstream>
#include <functional>
#include <sstream>
#include <utility>
#include <toml++/toml.h>

namespace shockdem::io {
namespace {

std::string type_name(const toml::node& n) {
    switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
    }
}

// Levenshtein distance, for "did you mean" on misspelt keys.
std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

} // namespace

// ---- TomlDocument ---------------------------------------------------------------------------------------

TomlDocument::~TomlDocument() = default;
TomlDocument::TomlDocument(TomlDocument&&) noexcept = default;
TomlDocument& TomlDocument::operator=(TomlDocument&&) noexcept = default;

TomlDocument TomlDocument::parse_string(std::string_view text, std::string display_name) {
    TomlDocument doc;
    doc.name_ = std::move(display_name);
    try {
        doc.root_ = std::make_unique<toml::table>(toml::parse(text, doc.name_));
    } catch (const toml::parse_error& e) {
        const auto& b = e.source().begin;
        throw InputError(fmt::format("{}:{}:{}: malformed TOML: {}", doc.name_, b.line, b.column, e.description()));
    }
    return doc;
}

TomlDocument TomlDocument::parse_file(const std::filesystem::path& file) {
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        throw InputError(fmt::format("{}: is a directory, not a TOML file", file.string()));
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot open file for reading", file.string()));
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw InputError(fmt::format("{}: read error", file.string()));
    return parse_string(ss.str(), file.string());
}

TomlTable TomlDocument::root() const { return TomlTable(this, root_.get(), ""); }

void TomlDocument::reject_unknown_keys() const {
    // Walk in file order; report the earliest unused key. A used key covers its whole subtree only if it is
    // a leaf value or an inline {value, source} quantity (which the reader consumed as one).
    struct Hit {
        std::string key;
        toml::source_position pos;
    };
    std::optional<Hit> first;
    std::function<void(const toml::table&, const std::string&)> walk = [&](const toml::table& t, const std::string& prefix) {
        for (const auto& [k, v] : t) {
            const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
            if (!used_.count(key)) {
                const auto pos = k.source().begin;
                if (!first || pos.line < first->pos.line || (pos.line == first->pos.line && pos.column < first->pos.column))
                    first = Hit{key, pos};
                continue;
            }
            if (const auto* sub = v.as_table(); sub && !used_.count(key + "#leaf")) walk(*sub, key);
        }
    };
    walk(*root_, "");
    if (first && overrides_.count(first->key))
        throw InputError(fmt::format("{}: unknown key '{}'", overrides_.at(first->key), first->key));
    if (first)
        throw InputError(fmt::format("{}:{}:{}: unknown key '{}'", name_, first->pos.line, first->pos.column, first->key));
}

void TomlDocument::set_override(std::string_view dotted_key, std::string_view value, const std::string& origin) {
    std::vector<std::string> parts;
    for (std::size_t start = 0;;) {
        const std::size_t dot = dotted_key.find('.', start);
        parts.emplace_back(dotted_key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
        if (parts.back().empty()) throw InputError(fmt::format("{}: malformed key '{}'", origin, dotted_key));
        if (dot == std::string_view::npos) break;
        start = dot + 1;
    }
    toml::table* cur = root_.get();
    std::string path;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
        path += (path.empty() ? "" : ".") + parts[i];
        toml::node* sub = cur->get(parts[i]);
        if (!sub) {
            cur->insert(parts[i], toml::table{});
            sub = cur->get(parts[i]);
        }
        if (!sub->is_table())
            throw InputError(fmt::format("{}: '{}' is a value, not a table, in {}", origin, path, name_));
        cur = sub->as_table();
    }
    toml::table parsed;
    try {
        parsed = toml::parse(fmt::format("v = {}", value), origin);
    } catch (const toml::parse_error&) {
        parsed = toml::table{};
        parsed.insert("v", std::string(value));  // not a TOML value: a bare string such as 9um
    }
    parsed.get("v")->visit([&](auto&& v) { cur->insert_or_assign(parts.back(), std::move(v)); });
    overrides_[std::string(dotted_key)] = origin;
}

std::string TomlDocument::where(std::string_view dotted_key) const {
    if (auto it = overrides_.find(std::string(dotted_key)); it != overrides_.end())
        return fmt::format("{}: key '{}'", it->second, dotted_key);
    const toml::node_view<const toml::node> n = std::as_const(*root_).at_path(dotted_key);
    if (!n) return fmt::format("{}: key '{}'", name_, dotted_key);
    const auto& b = n.node()->source().begin;
    return fmt::format("{}:{}:{}: key '{}'", name_, b.line, b.column, dotted_key);
}

std::vector<std::string> TomlDocument::normalised_lines(const std::set<std::string>& exclude) const {
    std::vector<std::string> out;
    std::function<void(const toml::table&, const std::string&, bool)> walk = [&](const toml::table& t,
                                                                                 const std::string& prefix, bool quantity) {
        for (const auto& [k, v] : t) {
            const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
            if (exclude.count(key) || (quantity && k.str() == "source")) continue;
            if (const auto* sub = v.as_table()) {
                walk(*sub, key, sub->contains("value"));
                continue;
            }
            std::ostringstream os;
            v.visit([&](const auto& x) { os << x; });
            out.push_back(key + " = " + os.str());
        }
    };
    walk(*root_, "", false);
    std::sort(out.begin(), out.end());
    return out;
}

// ---- TomlTable ------------------------------------------------------------------------------------------

std::string TomlTable::dotted(std::string_view key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

std::string TomlTable::where_node(const toml::node& n, std::string_view key) const {
    if (auto it = doc_->overrides_.find(dotted(key)); it != doc_->overrides_.end())
        return fmt::format("{}: key '{}'", it->second, dotted(key));
    const auto& b = n.source().begin;
    return fmt::format("{}:{}:{}: key '{}'", doc_->name_, b.line, b.column, dotted(key));
}

std::string TomlTable::where(std::string_view key) const {
    if (const toml::node* n = t_->get(key)) return where_node(*n, key);
    return fmt::format("{}: key '{}'", doc_->name_, dotted(key));
}

const toml::node* TomlTable::node(std::string_view key) const {
    const toml::node* n = t_->get(key);
    if (n) doc_->used_.insert(dotted(key));
    return n;
}

std::string TomlTable::missing(std::string_view key, std::string_view what) const {
    std::string msg = fmt::format("{}: missing key '{}' ({})", doc_->name_, dotted(key), what);
    // A misspelt key is usually what is behind a missing one: name the closest unread key of this table.
    for (const auto& [k, v] : *t_) {
        if (doc_->used_.count(dotted(k.str())) || edit_distance(k.str(), key) > 3) continue;
        msg += fmt::format("; did you mean '{}' (line {})?", k.str(), k.source().begin.line);
        break;
    }
    return msg;
}

bool TomlTable::has(std::string_view key) const { return t_->contains(key); }

std::vector<std::string> TomlTable::keys() const {
    std::vector<std::string> out;
    for (const auto& [k, v] : *t_) out.emplace_back(k.str());
    return out;
}

std::optional<TomlTable> TomlTable::table(std::string_view key) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    const auto* t = n->as_table();
    if (!t) throw InputError(fmt::format("{}: expected a table, found {}", where_node(*n, key), type_name(*n)));
    return TomlTable(doc_, t, dotted(key));
}

TomlTable TomlTable::require_table(std::string_view key) const {
    if (auto t = table(key)) return *t;
    throw InputError(fmt::format("{}: missing table [{}]", doc_->name_, dotted(key)));
}

std::optional<double> TomlTable::optional_quantity(std::string_view key, units::Dimension d) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    const std::string loc = where_node(*n, key);
    const toml::node* value = n;
    if (const auto* t = n->as_table()) {
        // { value = "...", source = "..." }: consumed as one leaf; any other member is an error.
        doc_->used_.insert(dotted(key) + "#leaf");
        for (const auto& [k, v] : *t)
            if (k.str() != "value" && k.str() != "source")
                throw InputError(fmt::format("{}: unknown member '{}' (a quantity table has 'value' and 'source')", loc,
                                             k.str()));
        value = t->get("value");
        if (!value) throw InputError(fmt::format("{}: quantity table has no 'value'", loc));
    }
    if (const auto* s = value->as_string()) return units::parse_quantity(s->get(), d, loc);
    if (value->is_number()) {
        // An integer beyond 2^53 has no exact double (toml++ then gives no value<double>()): take the nearest one;
        // the key's range check decides whether it is acceptable.
        const double x = value->is_integer() ? static_cast<double>(value->as_integer()->get())
                                             : value->as_floating_point()->get();
        if (d == units::Dimension::Dimensionless) return x;
        throw InputError(fmt::format("{}: {} has no unit; write it as a string with one of: {} (e.g. \"{} {}\")", loc, x,
                                     units::accepted_units(d), x,
                                     units::accepted_units(d).substr(0, units::accepted_units(d).find(','))));
    }
    throw InputError(fmt::format("{}: expected a {} , found {}", loc, units::dimension_name(d), type_name(*value)));
}

double TomlTable::quantity(std::string_view key, units::Dimension d) const {
    if (auto q = optional_quantity(key, d)) return *q;
    throw InputError(missing(key, units::dimension_name(d)));
}

std::string TomlTable::source_of(std::string_view key) const {
    const toml::node* n = t_->get(key);
    if (!n || !n->is_table()) return {};
    if (const auto* s = n->as_table()->get("source"); s && s->is_string()) return s->value<std::string>().value();
    return {};
}

std::optional<std::string> TomlTable::optional_string(std::string_view key) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (const auto* s = n->as_string()) return s->get();
    throw InputError(fmt::format("{}: expected a string, found {}", where_node(*n, key), type_name(*n)));
}

std::string TomlTable::string(std::string_view key) const {
    if (auto s = optional_string(key)) return *s;
    throw InputError(missing(key, "a string"));
}

std::optional<long long> TomlTable::optional_integer(std::string_view key) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (const auto* i = n->as_integer()) return i->get();
    throw InputError(fmt::format("{}: expected an integer, found {}", where_node(*n, key), type_name(*n)));
}

long long TomlTable::integer(std::string_view key) const {
    if (auto i = optional_integer(key)) return *i;
    throw InputError(missing(key, "an integer"));
}

std::optional<bool> TomlTable::optional_boolean(std::string_view key) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (const auto* b = n->as_boolean()) return b->get();
    throw InputError(fmt::format("{}: expected true or false, found {}", where_node(*n, key), type_name(*n)));
}

} // namespace shockdem::io
