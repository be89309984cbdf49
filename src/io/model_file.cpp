#include "io/model_file.hpp"

#include "io/hdf5_file.hpp"
#include "io/xdmf_writer.hpp"

namespace shockdem::io {

void write_model_file(const std::filesystem::path& h5, const ModelFileData& m) {
    const std::size_t n = m.x.size();
    std::vector<double> xy(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
        xy[2 * i] = m.x[i];
        xy[2 * i + 1] = m.y[i];
    }
    h5::File f = h5::File::create(h5);
    f.write<double>("/particles/xy", xy, 2);
    XdmfSnapshot s;
    s.h5_file = h5.filename().string();
    s.points = n;
    for (const auto& a : m.fields) {
        f.write<double>("/particles/" + a.name, a.values);
        s.attributes.push_back({a.name, "/particles/" + a.name, false, 1});
    }
    for (const auto& a : m.int_fields) {
        f.write<std::int64_t>("/particles/" + a.name, a.values);
        s.attributes.push_back({a.name, "/particles/" + a.name, true, 1});
    }
    for (const auto& t : m.tables) f.write<double>("/" + t.name, t.values);
    f.ensure_group("/model");
    for (const auto& [k, v] : m.attributes) f.set_attribute("/model", k, v);
    for (const auto& [k, v] : m.text_attributes) f.set_attribute("/model", k, v);
    f.close();
    write_xdmf(std::filesystem::path(h5).replace_extension(".xdmf"), {s});
}

} // namespace shockdem::io
