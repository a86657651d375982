#pragma once
/// @file CHeaderText.h
/// @brief The C text of a generated model header (private to koopman_export): constants with
/// enough digits for a double (%.17g) behind KW_LITERAL, arrays in KW_ROM, code templates
/// whose `@P@` / `@U@` become the header's lower- and upper-case prefix.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace koopman::cheader {

/// InputError "saved model: field 'F' what".
[[noreturn]] void bad(const std::string& field, const std::string& what);
/// InputError "cannot export a C header: why".
[[noreturn]] void refuse(const std::string& why);

class Text {
public:
    explicit Text(std::string prefix);

    /// The comment block (`about`, one line a line), include guard, includes, KW_ macros.
    void opening(const std::string& about);
    /// `#define <U>_<name> value /* comment */`
    void define(const std::string& name, long long value, const std::string& comment);
    /// `static const KW_ROM KW_REAL <U>_<name>[n]`; InputError naming `name` if not finite.
    void vector(const std::string& name, const std::vector<double>& values,
                const std::string& comment);
    /// A rows x cols matrix (data row-major) as `[rows][cols]`.
    void matrix(const std::string& name, int rows, int cols, const std::vector<double>& data,
                const std::string& comment);
    /// A stack of pages rows x cols matrices as `[pages][rows][cols]`.
    void stack(const std::string& name, int pages, int rows, int cols,
               const std::vector<double>& data, const std::string& comment);
    /// Non-negative integers in the smallest of uint8_t / uint16_t / uint32_t that holds them.
    void indices(const std::string& name, const std::vector<std::uint32_t>& values,
                 const std::string& comment);
    /// C code with `@P@` and `@U@` replaced by the prefixes.
    void code(const std::string& text);
    void blank() { out_ << '\n'; }
    void closing();

    [[nodiscard]] std::string str() const { return out_.str(); }
    [[nodiscard]] const std::string& prefix() const { return lower_; }

    /// KW_LITERAL(%.17g), with a '.' added where the number has none (so `f` can follow).
    [[nodiscard]] static std::string literal(double v, const std::string& name);

private:
    void numbers(const std::vector<double>& values, std::size_t begin, std::size_t count,
                 const std::string& name, const std::string& indent);

    std::ostringstream out_;
    std::string lower_;
    std::string upper_;
};

} // namespace koopman::cheader
