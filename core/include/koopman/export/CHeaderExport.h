#pragma once
/// @file CHeaderExport.h
/// @brief A saved model as a freestanding C99 header for a microcontroller (docs/export.md,
/// "C header"): the scaling (METHOD.md §2), the delay embedding (§3), the lifting of the
/// basis (§4–§5) generated from the basis's own description of its terms (the exponent and
/// multiplier vectors, the Gaussian centres that MODEL.json's "basis" holds), the matrices,
/// and a state struct with `init` and `step` that reproduce the free run of §7 in physical
/// units. No allocation, no libc beyond <math.h>; the includer picks `KW_REAL` (float or
/// double, default double) and may place the constants with `KW_ROM` (e.g. `__flash`).
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace koopman {

/// @brief What the header says about where it came from, and the names it declares.
struct CHeaderOptions {
    /// C identifier prefix of everything the header declares (`<prefix>_step`,
    /// `<PREFIX>_LIFTED_DIM`); empty: "kw_model".
    std::string prefix;
    /// The workbench that generates the header (named in its comment block).
    std::string workbenchVersion;
    /// The model file it was generated from (named in the comment block).
    std::string source;
};

/// The header's text for a saved model (MODEL.json as savedModelJson writes it, with its
/// "model" as the model's own toJson()). Throws InputError with the reason for a model the
/// header cannot hold: the SSM (its free run starts from a least-squares initial state), a
/// kernel-route model (no feature matrices), another plugin's model or basis, a malformed
/// or non-finite field (named).
[[nodiscard]] std::string cHeaderText(const nlohmann::json& savedModel,
                                      const CHeaderOptions& options);

/// Writes a header's text (cHeaderText) to `file` through a temporary sibling renamed into
/// place, so a failed write leaves nothing half-written. Errors are InputError naming the file.
void writeCHeaderFile(const std::string& text, const std::filesystem::path& file);

/// `text` as a C identifier: lower-case letters, digits and '_', starting with a letter
/// ("kw_" prefixed otherwise), at most 40 characters; "kw_model" for an empty text.
[[nodiscard]] std::string cIdentifier(const std::string& text);

} // namespace koopman
