#include "io/timeseries_writer.hpp"

#include "core/error.hpp"

#include <cmath>
#include <fmt/format.h>
#include <sstream>
#include <stdexcept>

namespace shockdem::io {
namespace {
std::string header(const std::vector<std::string>& columns) {
    std::string h;
    for (const auto& c : columns) h += (h.empty() ? "" : ",") + c;
    return h;
}
} // namespace

TimeSeriesWriter::TimeSeriesWriter(std::filesystem::path file, std::vector<std::string> columns)
    : file_(std::move(file)), columns_(std::move(columns)) {
    if (columns_.empty() || columns_.front() != "step") throw std::logic_error("time series: first column must be 'step'");
    out_.open(file_, std::ios::trunc);
    if (!out_) throw std::runtime_error(fmt::format("{}: cannot write time series", file_.string()));
    out_ << header(columns_) << '\n';
    out_.flush();
}

TimeSeriesWriter TimeSeriesWriter::resume(std::filesystem::path file, std::vector<std::string> columns, std::int64_t last_step,
                                          std::int64_t every) {
    std::vector<std::string> keep;
    {
        std::ifstream in(file);
        if (!in) throw InputError(fmt::format("{}: cannot read the time series of the run being restarted", file.string()));
        std::string line;
        std::getline(in, line);
        if (line != header(columns))
            throw InputError(fmt::format("{}: header '{}' differs from this run's columns", file.string(), line));
        while (std::getline(in, line)) {
            if (line.empty()) continue;
            const auto step = static_cast<std::int64_t>(std::stod(line.substr(0, line.find(','))));
            if (step <= last_step && step % every == 0) keep.push_back(line);
        }
    }
    TimeSeriesWriter w;
    w.file_ = std::move(file);
    w.columns_ = std::move(columns);
    w.out_.open(w.file_, std::ios::trunc);
    if (!w.out_) throw std::runtime_error(fmt::format("{}: cannot write time series", w.file_.string()));
    w.out_ << header(w.columns_) << '\n';
    for (const auto& l : keep) w.out_ << l << '\n';
    w.out_.flush();
    return w;
}

void TimeSeriesWriter::append(const std::vector<double>& row) {
    if (row.size() != columns_.size())
        throw std::logic_error(fmt::format("time series row has {} values for {} columns", row.size(), columns_.size()));
    std::string line;
    for (std::size_t k = 0; k < row.size(); ++k) {
        // Never a NaN row: a non-finite value means the run diverged, which is an error of the run.
        if (!std::isfinite(row[k]))
            throw SolverError(fmt::format("{}: column {} is {} at row step {:.17g}: the run diverged", file_.string(),
                                          columns_[k], row[k], row[0]));
        line += fmt::format("{}{:.17g}", k ? "," : "", row[k]);
    }
    out_ << line << '\n';
    out_.flush();
    if (!out_) throw std::runtime_error(fmt::format("{}: write failed (disk full?)", file_.string()));
}

} // namespace shockdem::io
