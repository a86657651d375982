#pragma once
/// @file ModelExport.h
/// @brief Writes a saved model's arrays (ModelArrays.h) for other tools: a MATLAB v5 .mat
/// file through libmatio (one struct, `sysid`, laid out like a ksysid user expects) and a
/// NumPy .npz (one .npy per array in a zip written with libzip). docs/export.md lists every
/// variable. Both write a temporary sibling and rename it, so a failed export leaves no
/// half-written file; errors are one InputError line naming the file.
#include "koopman/export/ModelArrays.h"

#include <filesystem>
#include <string>

namespace koopman {

/// The MATLAB variable that holds everything: sysid.params.n, sysid.model.A, …
inline constexpr const char* kMatStructName = "sysid";

/// MATLAB v5: a 1x1 struct `sysid` with one 1x1 struct per group. Real and integer arrays
/// are doubles (integers beyond 2^53 in magnitude: int64), a vector is a column, a matrix
/// keeps its rows and columns, a stack {pages, rows, cols} is rows x cols x pages; text is a
/// char row, a text list a column cell of char rows.
void writeMatFile(const ModelArrays& arrays, const std::filesystem::path& file);

/// NumPy: `<group>_<name>.npy` per array, format 1.0, C order, dtype '<f8', '<i8' or '<U…'.
void writeNpzFile(const ModelArrays& arrays, const std::filesystem::path& file);

/// The bytes of one .npy file (the zip member writeNpzFile stores for `array`).
[[nodiscard]] std::string npyBytes(const ExportArray& array);

/// The key of `array` in the .npz (its member name without ".npy").
[[nodiscard]] std::string npzKey(const ExportArray& array);

} // namespace koopman
