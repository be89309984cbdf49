#pragma once
// The time-series table of a run (energies, momentum, ...): a CSV file with a header row, one row per
// sample, flushed after every row so a crashed run keeps its history. Values are written with %.17g so a
// restarted run's rows can be compared bit for bit with a continuous run's.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace shockdem::io {

class TimeSeriesWriter {
public:
    // Starts a new file (truncates). The first column must be "step".
    TimeSeriesWriter(std::filesystem::path file, std::vector<std::string> columns);
    // Restart: keeps the header and the rows of an existing file with step <= last_step that lie on the
    // cadence (step % every == 0; an earlier run's off-cadence end-of-run row is dropped, so a restarted series
    // equals an uninterrupted one), then appends. Throws InputError if the existing header differs.
    static TimeSeriesWriter resume(std::filesystem::path file, std::vector<std::string> columns, std::int64_t last_step,
                                   std::int64_t every = 1);

    void append(const std::vector<double>& row);
    const std::filesystem::path& file() const { return file_; }

private:
    TimeSeriesWriter() = default;
    std::filesystem::path file_;
    std::vector<std::string> columns_;
    std::ofstream out_;
};

} // namespace shockdem::io
