#include "io/hdf5_file.hpp"

#include "core/error.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <algorithm>
#include <stdexcept>

namespace shockdem::io::h5 {
namespace {

// HDF5 prints its error stack to stderr by default; shockdem reports one line instead.
void silence_hdf5() {
    static const bool done = [] {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        return true;
    }();
    (void)done;
}

// Closes an hid_t on scope exit.
struct Id {
    hid_t id;
    herr_t (*close)(hid_t);
    Id(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
    ~Id() {
        if (id >= 0) close(id);
    }
    Id(const Id&) = delete;
    Id& operator=(const Id&) = delete;
    operator hid_t() const { return id; }
    bool ok() const { return id >= 0; }
};

std::string parent_of(const std::string& path) {
    const auto slash = path.rfind('/');
    return slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
}

} // namespace

long long native_double() { return H5T_NATIVE_DOUBLE; }
long long native_float() { return H5T_NATIVE_FLOAT; }
long long native_int64() { return H5T_NATIVE_INT64; }
long long native_int32() { return H5T_NATIVE_INT32; }
long long native_uint64() { return H5T_NATIVE_UINT64; }
long long native_uint32() { return H5T_NATIVE_UINT32; }
long long native_uint8() { return H5T_NATIVE_UINT8; }

File File::create(const std::filesystem::path& file) {
    silence_hdf5();
    // No modification times in object headers (root group included): two runs that write the same data write the
    // same bytes, so outputs can be compared file by file (runs on any thread count, restarts).
    Id fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
    H5Pset_obj_track_times(fcpl, 0);
    const hid_t id = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT);
    if (id < 0) throw std::runtime_error(fmt::format("{}: cannot create HDF5 file", file.string()));
    return File(id, file.string());
}

File File::open_read(const std::filesystem::path& file) {
    silence_hdf5();
    if (!std::filesystem::exists(file)) throw InputError(fmt::format("{}: no such file", file.string()));
    if (H5Fis_hdf5(file.c_str()) <= 0)
        throw InputError(fmt::format("{}: not an HDF5 file (or its superblock is corrupted)", file.string()));
    const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id < 0) throw InputError(fmt::format("{}: cannot open HDF5 file (truncated or corrupted)", file.string()));
    File f(id, file.string());
    f.read_only_ = true;
    return f;
}

File::File(File&& o) noexcept : id_(o.id_), name_(std::move(o.name_)), read_only_(o.read_only_) { o.id_ = -1; }
File& File::operator=(File&& o) noexcept {
    if (this != &o) {
        if (id_ >= 0) H5Fclose(id_);
        id_ = o.id_;
        name_ = std::move(o.name_);
        read_only_ = o.read_only_;
        o.id_ = -1;
    }
    return *this;
}
File::~File() {
    if (id_ >= 0) H5Fclose(id_);
}

void File::fail(const std::string& what) const {
    const std::string msg = fmt::format("{}: {}", name_, what);
    if (read_only_) throw InputError(msg);  // reading a user-given file (a restart): bad input
    throw std::runtime_error(msg);
}

bool File::exists(const std::string& path) const {
    if (path == "/") return true;
    // Check each component: H5Lexists fails (not false) when an intermediate link is missing.
    std::size_t pos = 0;
    while (pos != std::string::npos) {
        pos = path.find('/', pos + 1);
        const std::string prefix = path.substr(0, pos);
        if (H5Lexists(id_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    return true;
}

void File::flush() {
    if (H5Fflush(id_, H5F_SCOPE_GLOBAL) < 0) fail("H5Fflush failed (disk full?)");
}

void File::close() {
    if (id_ >= 0 && H5Fclose(id_) < 0) {
        id_ = -1;
        fail("closing failed (disk full?)");
    }
    id_ = -1;
}

void File::ensure_group(const std::string& path) {
    if (exists(path)) return;
    Id lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_create_intermediate_group(lcpl, 1);
    Id gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
    H5Pset_obj_track_times(gcpl, 0);  // see create(): same data, same bytes
    Id g(H5Gcreate2(id_, path.c_str(), lcpl, gcpl, H5P_DEFAULT), H5Gclose);
    if (!g.ok()) fail(fmt::format("cannot create group {}", path));
}

void File::write_raw(const std::string& path, long long type, const void* data, std::size_t rows, std::size_t cols) {
    ensure_group(parent_of(path));
    const hsize_t dims[2] = {rows, cols};
    Id space(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose);
    Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_obj_track_times(dcpl, 0);  // see create(): same data, same bytes
    Id dset(H5Dcreate2(id_, path.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose);
    if (!dset.ok()) fail(fmt::format("cannot create dataset {} (exists already?)", path));
    if (rows * cols > 0 && H5Dwrite(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
        fail(fmt::format("cannot write dataset {}", path));
}

std::vector<std::size_t> File::shape(const std::string& path) const {
    if (!exists(path)) fail(fmt::format("missing dataset {}", path));
    Id dset(H5Dopen2(id_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dset.ok()) fail(fmt::format("cannot open dataset {}", path));
    Id space(H5Dget_space(dset), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank < 0 || rank > 2) fail(fmt::format("dataset {} has an unexpected rank", path));
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(space, dims, nullptr);
    std::vector<std::size_t> out;
    for (int i = 0; i < rank; ++i) out.push_back(dims[i]);
    return out;
}

namespace {
herr_t collect_dataset(hid_t, const char* name, const H5O_info_t* info, void* out) {
    if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(out)->push_back(std::string("/") + name);
    return 0;
}
} // namespace

std::vector<std::string> File::datasets() const {
    std::vector<std::string> out;
    if (H5Ovisit(id_, H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &out) < 0) fail("cannot list datasets");
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<unsigned char> File::read_bytes(const std::string& path) const {
    Id dset(H5Dopen2(id_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dset.ok()) fail(fmt::format("missing dataset {}", path));
    Id type(H5Dget_type(dset), H5Tclose);
    std::vector<unsigned char> out(element_count(path) * H5Tget_size(type));
    if (!out.empty() && H5Dread(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
        fail(fmt::format("cannot read dataset {}", path));
    return out;
}

std::size_t File::element_count(const std::string& path) const {
    std::size_t n = 1;
    for (auto d : shape(path)) n *= d;
    return n;
}

void File::read_raw(const std::string& path, long long type, void* data, std::size_t count) const {
    Id dset(H5Dopen2(id_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dset.ok()) fail(fmt::format("missing dataset {}", path));
    if (count > 0 && H5Dread(dset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
        fail(fmt::format("cannot read dataset {} (truncated or corrupted file)", path));
}

namespace {
Id open_object(hid_t file, const std::string& object) { return Id(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose); }
} // namespace

void File::set_attribute(const std::string& object, const std::string& name, double value) {
    ensure_group(object.empty() ? "/" : object);
    Id obj = open_object(id_, object);
    Id space(H5Screate(H5S_SCALAR), H5Sclose);
    if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
    Id a(H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!a.ok() || H5Awrite(a, H5T_NATIVE_DOUBLE, &value) < 0) fail(fmt::format("cannot write attribute {}@{}", object, name));
}

void File::set_attribute(const std::string& object, const std::string& name, std::int64_t value) {
    ensure_group(object.empty() ? "/" : object);
    Id obj = open_object(id_, object);
    Id space(H5Screate(H5S_SCALAR), H5Sclose);
    if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
    Id a(H5Acreate2(obj, name.c_str(), H5T_NATIVE_INT64, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!a.ok() || H5Awrite(a, H5T_NATIVE_INT64, &value) < 0) fail(fmt::format("cannot write attribute {}@{}", object, name));
}

void File::set_attribute(const std::string& object, const std::string& name, const std::string& value) {
    ensure_group(object.empty() ? "/" : object);
    Id obj = open_object(id_, object);
    Id type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, value.empty() ? 1 : value.size());
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    Id space(H5Screate(H5S_SCALAR), H5Sclose);
    if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
    Id a(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    const std::string buf = value.empty() ? std::string(1, '\0') : value;
    if (!a.ok() || H5Awrite(a, type, buf.data()) < 0) fail(fmt::format("cannot write attribute {}@{}", object, name));
}

double File::attribute_double(const std::string& object, const std::string& name) const {
    if (!exists(object)) fail(fmt::format("missing object {}", object));
    Id obj = open_object(id_, object);
    Id a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
    double v = 0.0;
    if (!a.ok() || H5Aread(a, H5T_NATIVE_DOUBLE, &v) < 0) fail(fmt::format("missing attribute {}@{}", object, name));
    return v;
}

std::int64_t File::attribute_int(const std::string& object, const std::string& name) const {
    if (!exists(object)) fail(fmt::format("missing object {}", object));
    Id obj = open_object(id_, object);
    Id a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
    std::int64_t v = 0;
    if (!a.ok() || H5Aread(a, H5T_NATIVE_INT64, &v) < 0) fail(fmt::format("missing attribute {}@{}", object, name));
    return v;
}

std::string File::attribute_string(const std::string& object, const std::string& name) const {
    if (!exists(object)) fail(fmt::format("missing object {}", object));
    Id obj = open_object(id_, object);
    Id a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
    if (!a.ok()) fail(fmt::format("missing attribute {}@{}", object, name));
    Id type(H5Aget_type(a), H5Tclose);
    if (H5Tget_class(type) != H5T_STRING) fail(fmt::format("attribute {}@{} is not a string", object, name));
    std::string buf(H5Tget_size(type), '\0');
    if (H5Aread(a, type, buf.data()) < 0) fail(fmt::format("cannot read attribute {}@{}", object, name));
    while (!buf.empty() && buf.back() == '\0') buf.pop_back();
    return buf;
}

void File::append(const std::string& path, double value) {
    if (!exists(path)) {
        ensure_group(parent_of(path));
        const hsize_t dims[1] = {0}, maxdims[1] = {H5S_UNLIMITED}, chunk[1] = {256};
        Id space(H5Screate_simple(1, dims, maxdims), H5Sclose);
        Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
        H5Pset_chunk(dcpl, 1, chunk);
        H5Pset_obj_track_times(dcpl, 0);  // see create(): same data, same bytes
        Id d(H5Dcreate2(id_, path.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose);
        if (!d.ok()) fail(fmt::format("cannot create appendable dataset {}", path));
    }
    Id dset(H5Dopen2(id_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dset.ok()) fail(fmt::format("cannot open dataset {}", path));
    hsize_t n = 0;
    {
        Id space(H5Dget_space(dset), H5Sclose);
        H5Sget_simple_extent_dims(space, &n, nullptr);
    }
    const hsize_t new_size[1] = {n + 1};
    if (H5Dset_extent(dset, new_size) < 0) fail(fmt::format("cannot extend dataset {}", path));
    Id fspace(H5Dget_space(dset), H5Sclose);
    const hsize_t start[1] = {n}, count[1] = {1};
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
    Id mspace(H5Screate_simple(1, count, nullptr), H5Sclose);
    if (H5Dwrite(dset, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, &value) < 0)
        fail(fmt::format("cannot append to dataset {}", path));
}

} // namespace shockdem::io::h5
