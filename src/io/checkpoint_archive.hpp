#pragma once
// HDF5 archives for checkpoints, GROMACS style: one templated serialize(Archive&, State&) names every piece of
// state once and serves both directions, because both archives offer the same call
//     ar(name, value)   value: double&, std::int64_t&, std::string&, or std::vector<T>& of a number type.
// CheckpointWriter stores each value as a dataset /<name>; CheckpointReader replaces each value from the file
// (resizing vectors) and fails with one line naming the file and the missing or malformed dataset.
// Values are stored in their native binary types, so a round trip is bit-exact.
#include "io/hdf5_file.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace shockdem::io {

class CheckpointWriter {
public:
    static constexpr bool reading = false;
    // Writes to `file`.tmp; commit() renames it onto `file` so a crash never leaves a half-written checkpoint.
    explicit CheckpointWriter(std::filesystem::path file);
    template <class T>
    void operator()(const std::string& name, std::vector<T>& v) {
        file_.write<T>("/" + name, std::span<const T>(v));
    }
    void operator()(const std::string& name, double& v) { file_.write<double>("/" + name, std::span<const double>(&v, 1)); }
    void operator()(const std::string& name, std::int64_t& v) {
        file_.write<std::int64_t>("/" + name, std::span<const std::int64_t>(&v, 1));
    }
    // Text as a dataset of bytes (an attribute is limited to 64 KiB in HDF5's compact storage: a large deck
    // failed the end-of-run checkpoint); a terminating 0 keeps an empty text a non-empty dataset.
    void operator()(const std::string& name, std::string& v);
    void commit();
    // Removes the temporary file unless commit() ran (a failed write leaves no checkpoint.h5.tmp behind).
    ~CheckpointWriter();
    CheckpointWriter(const CheckpointWriter&) = delete;
    CheckpointWriter& operator=(const CheckpointWriter&) = delete;

private:
    std::filesystem::path final_;
    h5::File file_;
    bool committed_ = false;
};

class CheckpointReader {
public:
    static constexpr bool reading = true;
    explicit CheckpointReader(const std::filesystem::path& file);  // InputError if missing / not HDF5
    template <class T>
    void operator()(const std::string& name, std::vector<T>& v) {
        v = file_.read<T>(require("/" + name));
    }
    void operator()(const std::string& name, double& v) { v = scalar<double>(name); }
    void operator()(const std::string& name, std::int64_t& v) { v = scalar<std::int64_t>(name); }
    void operator()(const std::string& name, std::string& v);
    const std::string& file_name() const { return file_.name(); }

private:
    const std::string& require(const std::string& path);
    template <class T>
    T scalar(const std::string& name) {
        const auto v = file_.read<T>(require("/" + name));
        if (v.size() != 1) bad(name);
        return v[0];
    }
    [[noreturn]] void bad(const std::string& name) const;
    h5::File file_;
    std::string last_;
};

} // namespace shockdem::io
