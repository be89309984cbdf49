#pragma once
// One built model (`shockdem build`) as HDF5 + an XDMF index for ParaView: /particles/xy (N x 2) and one dataset
// per named field under /particles, extra tables (e.g. /grains/*) and numeric attributes on /model. The XDMF
// file sits next to the HDF5 file with the same stem (one Polyvertex grid, every particle field an attribute).
#include "io/hdf5_snapshot_writer.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace shockdem::io {

struct ModelFileData {
    std::span<const double> x, y;
    std::vector<NamedArray> fields;         // per element
    std::vector<NamedIntArray> int_fields;  // per element
    std::vector<NamedArray> tables;         // other datasets, by path ("grains/angle_deg")
    std::vector<std::pair<std::string, double>> attributes;  // on /model
    std::vector<std::pair<std::string, std::string>> text_attributes;
};

// Writes `h5` and `h5` with extension .xdmf. Throws std::runtime_error naming the file on failure.
void write_model_file(const std::filesystem::path& h5, const ModelFileData& m);

} // namespace shockdem::io
