#include "io/checkpoint_archive.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

namespace shockdem::io {

CheckpointWriter::CheckpointWriter(std::filesystem::path file)
    : final_(std::move(file)), file_(h5::File::create(final_.string() + ".tmp")) {}

void CheckpointWriter::operator()(const std::string& name, std::string& v) {
    std::vector<std::uint8_t> bytes(v.begin(), v.end());
    bytes.push_back(0);
    file_.write<std::uint8_t>("/" + name, bytes);
}

void CheckpointWriter::commit() {
    const std::string tmp = file_.name();
    file_.flush();
    file_.close();
    std::filesystem::rename(tmp, final_);
    committed_ = true;
}

CheckpointWriter::~CheckpointWriter() {
    if (committed_) return;
    const std::string tmp = final_.string() + ".tmp";
    try {
        file_.close();
    } catch (...) {
        // Closing a half-written file may fail (disk full); it is removed anyway.
    }
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
}

void CheckpointReader::operator()(const std::string& name, std::string& v) {
    const auto bytes = file_.read<std::uint8_t>(require("/" + name));
    if (bytes.empty() || bytes.back() != 0) bad(name);
    v.assign(bytes.begin(), bytes.end() - 1);
}

CheckpointReader::CheckpointReader(const std::filesystem::path& file) : file_(h5::File::open_read(file)) {
    if (!file_.exists("/step"))
        throw InputError(fmt::format("{}: not a shockdem checkpoint (no /step dataset)", file.string()));
}

const std::string& CheckpointReader::require(const std::string& path) {
    if (!file_.exists(path)) throw InputError(fmt::format("{}: checkpoint has no dataset {}", file_.name(), path));
    last_ = path;
    return last_;
}

void CheckpointReader::bad(const std::string& name) const {
    throw InputError(fmt::format("{}: checkpoint dataset /{} has the wrong size", file_.name(), name));
}

} // namespace shockdem::io
