#include "verification/study_material.hpp"

namespace shockdem::verification {

const io::MaterialFile& study_iron() {
    static const io::MaterialFile m = io::load_material_file(io::default_material_path());
    return m;
}

} // namespace shockdem::verification
