#pragma once
// The XDMF (version 2) index that makes shockdem's HDF5 snapshots a time series of point clouds in ParaView
// 5.11 (Xdmf2 reader): a temporal collection of Polyvertex grids, GeometryType XY, node-centred attributes,
// each DataItem a reference "file.h5:/path" relative to the index. Rewritten (atomically, through a rename)
// after each snapshot, so a run that crashes leaves a readable index of the snapshots written so far.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace shockdem::io {

struct XdmfAttribute {
    std::string name;
    std::string dataset;       // path inside the snapshot file, e.g. "/particles/vx"
    bool integer = false;      // Int, 8 bytes; otherwise Float, 8 bytes
    std::size_t components = 1;  // 1: Scalar; 3: Vector (x, y, z)
};

struct XdmfSnapshot {
    double time = 0.0;
    long long step = 0;        // simulation step (not written to the XML; used when a restart re-indexes)
    std::string h5_file;       // relative to the index file
    std::size_t points = 0;
    std::string geometry_dataset = "/particles/xy";  // points x 2
    std::vector<XdmfAttribute> attributes;
};

std::string xdmf_document(const std::vector<XdmfSnapshot>& snapshots);
// Writes `file` through `file.tmp` + rename.
void write_xdmf(const std::filesystem::path& file, const std::vector<XdmfSnapshot>& snapshots);

} // namespace shockdem::io
