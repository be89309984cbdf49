#pragma once
// Heap bytes held by containers (their capacity, not their size): the pieces of a structure's memory_bytes(), which
// `bench mechanics --memory` reports per element (as LAMMPS's memory_usage() does per class).
#include <cstddef>

namespace shockdem {

template <class... V>
std::size_t heap_bytes(const V&... v) {
    return (std::size_t{0} + ... + (v.capacity() * sizeof(typename V::value_type)));
}

} // namespace shockdem
