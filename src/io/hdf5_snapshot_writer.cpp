#include "io/hdf5_snapshot_writer.hpp"

#include "core/error.hpp"
#include "io/hdf5_file.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace shockdem::io {
namespace {

// The XDMF attribute list of a snapshot, kept in the file so a restart can rebuild the index:
// "name,dataset,int(0|1),components;..." (names are identifiers without ',' or ';').
std::string encode(const std::vector<XdmfAttribute>& attrs) {
    std::string s;
    for (const auto& a : attrs) s += fmt::format("{},{},{},{};", a.name, a.dataset, a.integer ? 1 : 0, a.components);
    return s;
}

std::vector<XdmfAttribute> decode(const std::string& s, const std::string& file) {
    std::vector<XdmfAttribute> out;
    std::size_t pos = 0;
    while (pos < s.size()) {
        const auto end = s.find(';', pos);
        const std::string item = s.substr(pos, end - pos);
        std::vector<std::string> parts;
        for (std::size_t p = 0;;) {
            const auto c = item.find(',', p);
            parts.push_back(item.substr(p, c == std::string::npos ? std::string::npos : c - p));
            if (c == std::string::npos) break;
            p = c + 1;
        }
        if (parts.size() != 4 || end == std::string::npos)
            throw InputError(fmt::format("{}: malformed xdmf_attributes attribute", file));
        out.push_back({parts[0], parts[1], parts[2] == "1", static_cast<std::size_t>(std::stoul(parts[3]))});
        pos = end + 1;
    }
    return out;
}

} // namespace

SnapshotSeries::SnapshotSeries(std::filesystem::path dir, std::string stem) : dir_(std::move(dir)), stem_(std::move(stem)) {
    std::filesystem::create_directories(dir_);
    // A run killed (SIGKILL) inside a write leaves its temporary file; nothing refers to it, remove it.
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir_, ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind(stem_ + "_", 0) == 0 && name.size() > 7 && name.substr(name.size() - 7) == ".h5.tmp")
            std::filesystem::remove(e.path(), ec);
    }
    std::filesystem::remove(xdmf_path().string() + ".tmp", ec);
}

std::filesystem::path SnapshotSeries::file_of(std::size_t k) const { return dir_ / fmt::format("{}_{:06d}.h5", stem_, k); }

std::filesystem::path SnapshotSeries::write(const SnapshotData& s) {
    const std::size_t n = s.x.size();
    auto check = [&](std::size_t len, const std::string& name) {
        if (len != n) throw std::logic_error(fmt::format("snapshot field {} has {} entries for {} points", name, len, n));
    };
    check(s.y.size(), "y");
    check(s.vx.size(), "vx");
    check(s.vy.size(), "vy");
    const auto path = file_of(index_.size());
    XdmfSnapshot entry;
    entry.time = s.time_s;
    entry.step = s.step;
    entry.h5_file = path.filename().string();
    entry.points = n;
    // Written under a temporary name and renamed when complete: a kill never leaves a half-written snapshot
    // under the name the index uses (a rename within a directory is atomic).
    const std::filesystem::path tmp = path.string() + ".tmp";
    try {
        h5::File f = h5::File::create(tmp);
        std::vector<double> xy(2 * n), vel(3 * n, 0.0);
        for (std::size_t i = 0; i < n; ++i) {
            xy[2 * i] = s.x[i];
            xy[2 * i + 1] = s.y[i];
            vel[3 * i] = s.vx[i];
            vel[3 * i + 1] = s.vy[i];
        }
        f.write<double>("/particles/xy", xy, 2);
        f.write<double>("/particles/velocity", vel, 3);
        entry.attributes.push_back({"velocity", "/particles/velocity", false, 3});
        for (const auto& [name, v] : {std::pair{"vx", s.vx}, std::pair{"vy", s.vy}}) {
            f.write<double>(fmt::format("/particles/{}", name), v);
            entry.attributes.push_back({name, fmt::format("/particles/{}", name), false, 1});
        }
        for (const auto& a : s.fields) {
            check(a.values.size(), a.name);
            f.write<double>("/particles/" + a.name, a.values);
            entry.attributes.push_back({a.name, "/particles/" + a.name, false, 1});
        }
        for (const auto& a : s.int_fields) {
            check(a.values.size(), a.name);
            f.write<std::int64_t>("/particles/" + a.name, a.values);
            entry.attributes.push_back({a.name, "/particles/" + a.name, true, 1});
        }
        for (const auto& c : s.profile) f.write<double>("/" + c.name, c.values);
        f.set_attribute("/", "time_s", s.time_s);
        f.set_attribute("/", "step", s.step);
        f.set_attribute("/", "points", static_cast<std::int64_t>(n));
        f.set_attribute("/", "xdmf_attributes", encode(entry.attributes));
        f.flush();
        f.close();
        std::filesystem::rename(tmp, path);
    } catch (...) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw;
    }
    index_.push_back(std::move(entry));
    write_xdmf(xdmf_path(), index_);
    return path;
}

void SnapshotSeries::resume(std::size_t count) {
    index_.clear();
    for (std::size_t k = 0; k < count; ++k) {
        const auto path = file_of(k);
        h5::File f = h5::File::open_read(path);
        XdmfSnapshot e;
        e.time = f.attribute_double("/", "time_s");
        e.step = f.attribute_int("/", "step");
        e.points = static_cast<std::size_t>(f.attribute_int("/", "points"));
        e.h5_file = path.filename().string();
        e.attributes = decode(f.attribute_string("/", "xdmf_attributes"), path.string());
        index_.push_back(std::move(e));
    }
}

void SnapshotSeries::drop_last() {
    if (index_.empty()) return;
    index_.pop_back();
    write_xdmf(xdmf_path(), index_);
}

} // namespace shockdem::io
