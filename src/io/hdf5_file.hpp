#pragma once
// A thin RAII layer over the HDF5 C API for shockdem's output and checkpoint files: datasets of numbers
// addressed by path ("/snapshots/000003/x"), intermediate groups created on demand, attributes, appendable
// 1D columns, and reads that fail with one line naming the file, the object and the reason.
// HDF5's own error stack printing is switched off; every failure is a shockdem exception instead.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace shockdem::io::h5 {

// Map of C++ element types to HDF5 native types (double, float, int64, int32, uint64, uint32, uint8).
template <class T>
struct NativeType;

class File {
public:
    // Truncates. Throws std::runtime_error "<file>: cannot create HDF5 file".
    static File create(const std::filesystem::path& file);
    // Read-only. Throws InputError "<file>: <reason>" (missing, not HDF5, corrupted).
    static File open_read(const std::filesystem::path& file);
    File(File&&) noexcept;
    File& operator=(File&&) noexcept;
    File(const File&) = delete;
    File& operator=(const File&) = delete;
    ~File();

    const std::string& name() const { return name_; }
    bool exists(const std::string& path) const;
    void flush();
    // Flushes and closes; the object is unusable afterwards.
    void close();

    // Writes a new dataset (rows x cols, row-major; cols = 1 means 1D) of T at `path`.
    template <class T>
    void write(const std::string& path, std::span<const T> data, std::size_t cols = 1);
    template <class T>
    std::vector<T> read(const std::string& path) const;
    // Every dataset in the file (full paths, sorted).
    std::vector<std::string> datasets() const;
    // The raw bytes of a dataset in its stored type (for exact comparisons).
    std::vector<unsigned char> read_bytes(const std::string& path) const;
    // Shape of a dataset (1 or 2 entries).
    std::vector<std::size_t> shape(const std::string& path) const;

    // Attributes on a group or dataset (created if the group does not exist).
    void set_attribute(const std::string& object, const std::string& name, double value);
    void set_attribute(const std::string& object, const std::string& name, std::int64_t value);
    void set_attribute(const std::string& object, const std::string& name, const std::string& value);
    double attribute_double(const std::string& object, const std::string& name) const;
    std::int64_t attribute_int(const std::string& object, const std::string& name) const;
    std::string attribute_string(const std::string& object, const std::string& name) const;

    // Appendable 1D double dataset (chunked, unlimited): created on first append.
    void append(const std::string& path, double value);

    void ensure_group(const std::string& path);

private:
    File(long long id, std::string name) : id_(id), name_(std::move(name)) {}
    void write_raw(const std::string& path, long long type, const void* data, std::size_t rows, std::size_t cols);
    void read_raw(const std::string& path, long long type, void* data, std::size_t count) const;
    std::size_t element_count(const std::string& path) const;
    [[noreturn]] void fail(const std::string& what) const;

    long long id_ = -1;  // hid_t
    std::string name_;
    bool read_only_ = false;
};

long long native_double();
long long native_float();
long long native_int64();
long long native_int32();
long long native_uint64();
long long native_uint32();
long long native_uint8();

template <> struct NativeType<double> { static long long id() { return native_double(); } };
template <> struct NativeType<float> { static long long id() { return native_float(); } };
template <> struct NativeType<std::int64_t> { static long long id() { return native_int64(); } };
template <> struct NativeType<std::int32_t> { static long long id() { return native_int32(); } };
template <> struct NativeType<std::uint64_t> { static long long id() { return native_uint64(); } };
template <> struct NativeType<std::uint32_t> { static long long id() { return native_uint32(); } };
template <> struct NativeType<std::uint8_t> { static long long id() { return native_uint8(); } };

template <class T>
void File::write(const std::string& path, std::span<const T> data, std::size_t cols) {
    write_raw(path, NativeType<T>::id(), data.data(), cols == 0 ? 0 : data.size() / cols, cols);
}

template <class T>
std::vector<T> File::read(const std::string& path) const {
    std::vector<T> out(element_count(path));
    read_raw(path, NativeType<T>::id(), out.data(), out.size());
    return out;
}

} // namespace shockdem::io::h5
