#pragma once
// Particle snapshots in HDF5, one self-contained file per snapshot (<stem>_NNNNNN.h5), plus the XDMF index
// <stem>.xdmf that ParaView opens as a time series of point clouds. Each file holds
//   /particles/xy (N x 2), /particles/velocity (N x 3, z = 0), one 1D dataset per per-element field
//   (stable element ids included), and the 1D profiles binned along x (one dataset per column, e.g. /profile/*),
// with attributes time_s and step on "/". A file is written, flushed (H5Fflush) and closed before the index
// is rewritten, so a run that dies leaves every finished snapshot readable.
#include "io/xdmf_writer.hpp"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace shockdem::io {

struct NamedArray {
    std::string name;   // dataset name, also the ParaView array name
    std::span<const double> values;
};
struct NamedIntArray {
    std::string name;
    std::span<const std::int64_t> values;
};

struct SnapshotData {
    double time_s = 0.0;
    std::int64_t step = 0;
    std::span<const double> x, y, vx, vy;
    std::vector<NamedArray> fields;         // per element, same length as x
    std::vector<NamedIntArray> int_fields;  // per element (id, body, grain)
    std::vector<NamedArray> profile;        // 1D profile columns, named by path under "/" ("profile/x_m")
};

class SnapshotSeries {
public:
    SnapshotSeries(std::filesystem::path dir, std::string stem);
    // Writes snapshot number size(); returns its file.
    std::filesystem::path write(const SnapshotData& s);
    std::size_t size() const { return index_.size(); }
    const std::vector<XdmfSnapshot>& index() const { return index_; }
    std::filesystem::path xdmf_path() const { return dir_ / (stem_ + ".xdmf"); }
    std::filesystem::path file_of(std::size_t k) const;

    // Restart: re-reads the first `count` snapshot files of an earlier run in the same directory and rebuilds
    // the index from them; later files of that run are left alone and will be overwritten.
    void resume(std::size_t count);
    // Forgets the newest snapshot (its file will be overwritten by the next write).
    void drop_last();

private:
    std::filesystem::path dir_;
    std::string stem_;
    std::vector<XdmfSnapshot> index_;
};

} // namespace shockdem::io
