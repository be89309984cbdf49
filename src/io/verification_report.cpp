#include "io/verification_report.hpp"

#include "core/error.hpp"
#include "io/table.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>

namespace shockdem::io {
namespace {

std::ofstream open_out(const std::filesystem::path& file) {
    std::ofstream out(file);
    if (!out) throw InputError(fmt::format("{}: cannot open for writing", file.string()));
    return out;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

} // namespace

std::vector<std::string> verification_columns(bool machine) {
    if (machine) return {"id", "quantity", "measured", "reference", "tolerance", "tolerance_kind", "unit", "verdict", "basis"};
    return {"id", "quantity", "measured", "reference", "tolerance", "unit", "verdict", "basis"};
}

// A FAIL row may carry a non-finite measured value (a NaN fails every comparison); it is shown in words, since
// the table refuses numbers that are not finite.
std::string cell_number(double v, int digits) { return std::isfinite(v) ? format_number(v, digits) : "not-finite"; }
std::string cell_exact(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "not-finite"; }

std::vector<std::string> verification_cells(const verify::CheckRow& r, bool machine) {
    if (!machine)
        return {r.id, r.quantity, cell_number(r.measured, 7), cell_number(r.reference, 7), verify::format_tolerance(r),
                r.unit, verify::verdict_name(r.verdict), verify::basis_name(r.basis)};
    const bool report = r.verdict == verify::Verdict::Report;
    return {r.id, r.quantity, cell_exact(r.measured), cell_exact(r.reference),
            report ? "" : fmt::format("{}", r.tolerance.value), report ? "" : (r.tolerance.relative ? "relative" : "absolute"),
            r.unit, verify::verdict_name(r.verdict), verify::basis_name(r.basis)};
}

Table verification_csv_table(const verify::RunSummary& run) {
    auto columns = verification_columns(true);
    columns.push_back("note");
    Table t(std::move(columns));
    for (const auto& c : run.cases)
        for (const auto& r : c.rows) {
            auto cells = verification_cells(r, true);
            cells.push_back(r.note);
            t.add_row(std::move(cells));
        }
    return t;
}

std::vector<std::filesystem::path> write_verification_report(const std::filesystem::path& dir, const verify::RunSummary& run) {
    std::error_code ec;
    std::filesystem::create_directories(dir / "figures", ec);
    std::filesystem::create_directories(dir / "tables", ec);
    if (ec) throw InputError(fmt::format("{}: cannot create report directory: {}", dir.string(), ec.message()));

    {
        auto out = open_out(dir / "results.csv");
        verification_csv_table(run).print(out, TableFormat::Csv);
    }
    {   // results.json
        nlohmann::json j;
        nlohmann::json by;
        for (std::size_t b = 0; b < verify::kBasisCount; ++b)
            if (run.passed_by_basis[b] > 0) by[verify::basis_name(static_cast<verify::Basis>(b))] = run.passed_by_basis[b];
        j["summary"] = {{"passed", run.passed},
                        {"validation_passed", run.validation_passed()},
                        {"consistency_passed", run.passed_with(verify::Basis::Consistency)},
                        {"passed_by_basis", by},
                        {"failed", run.failed},
                        {"reported", run.reported}};
        for (const auto& c : run.cases) {
            nlohmann::json jc{{"id", c.info.id}, {"title", c.info.title}, {"seconds", c.seconds}};
            for (const auto& r : c.rows)
                jc["rows"].push_back({{"id", r.id}, {"quantity", r.quantity}, {"measured", number_or_null(r.measured)},
                                      {"reference", number_or_null(r.reference)},
                                      {"tolerance", r.verdict == verify::Verdict::Report ? nlohmann::json(nullptr)
                                                                                         : nlohmann::json(r.tolerance.value)},
                                      {"tolerance_relative", r.tolerance.relative}, {"unit", r.unit},
                                      {"verdict", verify::verdict_name(r.verdict)},
                                      {"basis", verify::basis_name(r.basis)}, {"note", r.note}});
            j["cases"].push_back(jc);
        }
        open_out(dir / "results.json") << j.dump(2) << '\n';
    }
    std::vector<std::filesystem::path> figure_files;
    std::ofstream md = open_out(dir / "report.md");
    md << "# shockdem verification report\n\n" << run.summary_line() << ".\n\n"
       << "Every row names its basis (docs/verification.md): analytic, independent (verification/reference/), "
          "conservation, convergence and experiment rows are validation; consistency rows (round trips, identities, "
          "calibration targets) are regression guards and are not; study rows (REPORT) show a statement of the study "
          "next to what its equations give and neither pass nor fail.\n\n";
    // The rows grouped by basis, validation first.
    md << "## Rows by basis\n\n";
    for (std::size_t b = 0; b < verify::kBasisCount; ++b) {
        const auto basis = static_cast<verify::Basis>(b);
        std::vector<const verify::CheckRow*> rows;
        for (const auto& c : run.cases)
            for (const auto& r : c.rows)
                if (r.basis == basis) rows.push_back(&r);
        if (rows.empty()) continue;
        md << "### " << verify::basis_name(basis) << " (" << rows.size() << " rows)\n\n"
           << "| id | quantity | measured | reference | tolerance | unit | verdict | basis |\n"
              "|---|---|---|---|---|---|---|---|\n";
        for (const auto* r : rows) {
            md << "|";
            for (const auto& cell : verification_cells(*r)) md << ' ' << cell << " |";
            md << '\n';
        }
        md << '\n';
    }
    md << "## Cases\n\n";
    for (const auto& c : run.cases) {
        md << "### " << c.info.id << " — " << c.info.title << "\n\n";
        for (const auto& r : c.rows)
            if (!r.note.empty()) md << "- `" << r.id << "`: " << r.note << '\n';
        md << '\n';
        for (const auto& t : c.tables) {
            Table out(t.columns);
            for (const auto& row : t.rows) {
                std::vector<std::string> cells;
                for (double v : row) cells.push_back(format_number(v, 8));
                out.add_row(std::move(cells));
            }
            auto f = open_out(dir / "tables" / (t.id + ".csv"));
            out.print(f, TableFormat::Csv);
            md << "Table [`tables/" << t.id << ".csv`](tables/" << t.id << ".csv): " << t.title << "\n\n";
        }
        for (const auto& fig : c.figures) {
            nlohmann::json j{{"id", fig.id}, {"title", fig.title}, {"xlabel", fig.xlabel}, {"ylabel", fig.ylabel}};
            for (const auto& s : fig.series) j["series"].push_back({{"label", s.label}, {"x", s.x}, {"y", s.y}, {"style", s.style}});
            const auto file = dir / "figures" / (fig.id + ".json");
            open_out(file) << j.dump() << '\n';
            figure_files.push_back(file);
            md << "![" << fig.title << "](figures/" << fig.id << ".png)\n\n" << fig.caption << "\n\n";
        }
    }
    return figure_files;
}

} // namespace shockdem::io
