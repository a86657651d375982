#pragma once
/// @file ModelArrays.h
/// @brief A saved model (CONTRACT.md MODEL.json) as named arrays, the one layout that both
/// the MATLAB (.mat) and the NumPy (.npz) export write (docs/export.md): every matrix of the
/// model, the scaling, the basis description, the plugin ids and parameters, the channels.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace koopman {

/// @brief One exported variable: member `name` of group `group` (`sysid.<group>.<name>` in
/// MATLAB, `<group>_<name>` in the .npz).
struct ExportArray {
    enum class Kind {
        Real,    ///< doubles, copied bit for bit from MODEL.json
        Integer, ///< 64-bit integers (exponent and multiplier vectors, counts)
        Text,    ///< one UTF-8 string (shape {})
        TextList ///< UTF-8 strings (shape {count})
    };
    std::string group;
    std::string name;
    Kind kind = Kind::Real;
    /// C order (the last index fastest), as in MODEL.json's row-major data: {} for a scalar,
    /// {n} for a vector, {rows, cols} for a matrix, {pages, rows, cols} for a stack (KBM's H).
    std::vector<std::size_t> shape;
    std::vector<double> real;          ///< Kind::Real, in C order
    std::vector<std::int64_t> integer; ///< Kind::Integer, in C order
    std::vector<std::string> text;     ///< Kind::Text (one) and Kind::TextList

    [[nodiscard]] std::size_t count() const; ///< the product of `shape` (1 for a scalar)
};

/// @brief Every array of one saved model, in a fixed order: params, plugins, scaling,
/// channels, model, basis, nrmse, meta.
struct ModelArrays {
    std::vector<ExportArray> arrays;

    /// The array `group`.`name`, or null.
    [[nodiscard]] const ExportArray* find(const std::string& group, const std::string& name) const;
    /// The groups in their order of first appearance.
    [[nodiscard]] std::vector<std::string> groups() const;
};

/// The arrays of a saved model's JSON (MODEL.json as savedModelJson writes it). Matrices are
/// found wherever the model's own JSON holds one ({"rows", "cols", "data"}) or a list of them,
/// so a model plugin's matrices are exported without the exporter knowing the plugin. Throws
/// InputError naming the field for a document that is not a saved model or a malformed matrix.
[[nodiscard]] ModelArrays modelArraysOf(const nlohmann::json& savedModel);

/// `text` as a MATLAB field name and NumPy key: letters, digits and '_', starting with a
/// letter ("x" prefixed otherwise), at most 63 characters (MATLAB's limit).
[[nodiscard]] std::string exportName(const std::string& text);

} // namespace koopman
