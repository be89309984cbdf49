#include "io/checkpoint_archive.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

namespace shockdem::io {

CheckpointWriter::CheckpointWriter(std::filesystem::path file)
    : final_(std::move(file)), file_(h5::File::create(final_.string() + ".tmp")) {}

void CheckpointWriter::commit() {
    const std::string tmp = file_.name();
    file_.flush();
    file_.close();
    std::filesystem::rename(tmp, final_);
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
