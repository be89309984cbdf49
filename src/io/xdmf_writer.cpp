#include "io/xdmf_writer.hpp"

#include <fmt/format.h>
#include <fstream>
#include <stdexcept>

namespace shockdem::io {
namespace {

std::string data_item(const std::string& dims, bool integer, const std::string& ref) {
    return fmt::format("<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"8\" Format=\"HDF\">{}</DataItem>", dims,
                       integer ? "Int" : "Float", ref);
}

} // namespace

std::string xdmf_document(const std::vector<XdmfSnapshot>& snapshots) {
    std::string s = "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n <Domain>\n";
    s += "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < snapshots.size(); ++k) {
        const auto& sn = snapshots[k];
        s += fmt::format("   <Grid Name=\"snapshot_{:06d}\" GridType=\"Uniform\">\n", k);
        // %.17g: the time must round-trip so ParaView's time steps match the snapshot attributes.
        s += fmt::format("    <Time Value=\"{:.17g}\"/>\n", sn.time);
        s += fmt::format("    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" NodesPerElement=\"1\"/>\n", sn.points);
        s += "    <Geometry GeometryType=\"XY\">\n     " +
             data_item(fmt::format("{} 2", sn.points), false, sn.h5_file + ":" + sn.geometry_dataset) + "\n    </Geometry>\n";
        for (const auto& a : sn.attributes) {
            const std::string dims = a.components == 1 ? fmt::format("{}", sn.points) : fmt::format("{} {}", sn.points, a.components);
            s += fmt::format("    <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n     ", a.name,
                             a.components == 1 ? "Scalar" : "Vector");
            s += data_item(dims, a.integer, sn.h5_file + ":" + a.dataset) + "\n    </Attribute>\n";
        }
        s += "   </Grid>\n";
    }
    s += "  </Grid>\n </Domain>\n</Xdmf>\n";
    return s;
}

void write_xdmf(const std::filesystem::path& file, const std::vector<XdmfSnapshot>& snapshots) {
    const std::filesystem::path tmp = file.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error(fmt::format("{}: cannot write XDMF index", tmp.string()));
        out << xdmf_document(snapshots);
        out.flush();
        if (!out) throw std::runtime_error(fmt::format("{}: write failed (disk full?)", tmp.string()));
    }
    std::filesystem::rename(tmp, file);
}

} // namespace shockdem::io
