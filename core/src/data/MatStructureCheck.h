#pragma once
/// @file MatStructureCheck.h
/// @brief A pass over a MAT-file level 5 before libmatio reads it: every array's declared
/// element count must fit in the bytes the file gives it. A damaged or hostile 1 KB file can
/// otherwise declare a 1.9·10⁹-element cell, and matio allocates 15 GB for it and spends
/// half a minute reading past the end (found by fuzz_mat).
#include <cstddef>
#include <filesystem>

namespace koopman::detail {

/// Throws InputError naming the file when it has no level-5 header (v4 files are not read),
/// or an array of a level-5 file declares more elements than its bytes can hold, is nested
/// deeper than 32 arrays, or a compressed variable inflates beyond `inflateLimit` bytes. A
/// v7.3 file (HDF5 body) passes untouched: matio reads it through libhdf5.
void checkMatStructure(const std::filesystem::path& file,
                       std::size_t inflateLimit = std::size_t(1) << 30);

} // namespace koopman::detail
