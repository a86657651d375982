#include "CHeaderText.h"

#include "koopman/Error.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace koopman::cheader {

void bad(const std::string& field, const std::string& what) {
    throw InputError("saved model: field '" + field + "' " + what);
}

void refuse(const std::string& why) {
    throw InputError("cannot export a C header: " + why);
}

namespace {

/// Text safe inside a C comment: printable ASCII, no "*/".
std::string commentSafe(const std::string& text) {
    std::string out;
    for (const char c : text) {
        const auto u = static_cast<unsigned char>(c);
        const char safe = (u >= 32 && u < 127) ? c : '?';
        if (safe == '/' && !out.empty() && out.back() == '*')
            out += ' ';
        out += safe;
    }
    return out;
}

// The KW_ macros are shared by every generated header (one guard), so two models can be
// included in one file. KW_LITERAL suffixes constants with 'f' in a float build: the token
// paste KW_KIND_ ## KW_REAL tells the preprocessor which type the includer chose.
constexpr const char* kPrelude = R"(#include <math.h>
#include <stdint.h>

#ifndef KW_REAL
#define KW_REAL double
#endif
#ifndef KW_ROM
#define KW_ROM
#endif
#ifndef KW_LITERAL
#define KW_KIND_float 1
#define KW_KIND_double 2
#define KW_KIND_CAT2(a, b) a##b
#define KW_KIND_CAT(a, b) KW_KIND_CAT2(a, b)
#if KW_KIND_CAT(KW_KIND_, KW_REAL) == 1
#define KW_LITERAL(x) x##f
#define KW_SIN sinf
#define KW_COS cosf
#define KW_EXP expf
#elif KW_KIND_CAT(KW_KIND_, KW_REAL) == 2
#define KW_LITERAL(x) x
#define KW_SIN sin
#define KW_COS cos
#define KW_EXP exp
#else
#error "KW_REAL must be float or double"
#endif
#endif
)";

} // namespace

Text::Text(std::string prefix) : lower_(std::move(prefix)) {
    for (const char c : lower_)
        upper_ += char(std::toupper(static_cast<unsigned char>(c)));
}

void Text::opening(const std::string& about) {
    out_ << "/* " << lower_ << ".h: a Koopman model for prediction on a microcontroller.\n *\n";
    std::istringstream lines(about);
    for (std::string line; std::getline(lines, line);)
        out_ << " * " << commentSafe(line) << '\n';
    code(R"( *
 * Use (C99, freestanding: no allocation, nothing from libc beyond <math.h>):
 *   #define KW_REAL float        optional: float or double (the default)
 *   #define KW_ROM __flash       optional (avr-gcc -std=gnu99): the constants stay in flash
 *   #include "@P@.h"
 *   static @P@_state s;
 *   @P@_init(&s, y_recent, u_recent);
 *       y_recent: the measured outputs y_k, y_{k-1} .. y_{k-d} (@U@_OUTPUTS each, newest
 *       first); u_recent: the inputs u_{k-1} .. u_{k-d} (@U@_INPUTS each; unused when d = 0)
 *   every sample: status = @P@_step(&s, u_k, y_next);
 *       y_next: the predicted y_{k+1}; status 1 when the prediction diverged (a value not
 *       finite or a scaled output beyond 1e6, METHOD.md section 7): init again
 * All values are in the channels' physical units, in the order listed above; the free run
 * of koopman-cli predict is init at k = d of a part, then step with each measured input.
 */
#ifndef @U@_MODEL_HEADER
#define @U@_MODEL_HEADER

)");
    out_ << kPrelude << '\n';
}

void Text::define(const std::string& name, long long value, const std::string& comment) {
    out_ << "#define " << upper_ << '_' << name << ' ' << value;
    if (!comment.empty())
        out_ << " /* " << commentSafe(comment) << " */";
    out_ << '\n';
}

std::string Text::literal(double v, const std::string& name) {
    if (!std::isfinite(v))
        bad(name, "holds a value that is not finite");
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v);
    std::string s = text;
    if (s.find_first_of(".e") == std::string::npos)
        s += ".0";
    return "KW_LITERAL(" + s + ")";
}

void Text::numbers(const std::vector<double>& values, std::size_t begin, std::size_t count,
                   const std::string& name, const std::string& indent) {
    out_ << indent << '{';
    for (std::size_t i = 0; i < count; ++i) {
        if (i % 3 == 0)
            out_ << '\n' << indent << "    ";
        out_ << literal(values[begin + i], name) << (i + 1 < count ? "," : "");
        if (i + 1 < count && (i + 1) % 3 != 0)
            out_ << ' ';
    }
    out_ << '\n' << indent << '}';
}

void Text::vector(const std::string& name, const std::vector<double>& values,
                  const std::string& comment) {
    if (!comment.empty())
        out_ << "/* " << commentSafe(comment) << " */\n";
    out_ << "static const KW_ROM KW_REAL " << upper_ << '_' << name << '[' << values.size()
         << "] =\n";
    numbers(values, 0, values.size(), name, "");
    out_ << ";\n";
}

void Text::matrix(const std::string& name, int rows, int cols, const std::vector<double>& data,
                  const std::string& comment) {
    stack(name, 0, rows, cols, data, comment);
}

void Text::stack(const std::string& name, int pages, int rows, int cols,
                 const std::vector<double>& data, const std::string& comment) {
    if (!comment.empty())
        out_ << "/* " << commentSafe(comment) << " */\n";
    out_ << "static const KW_ROM KW_REAL " << upper_ << '_' << name;
    if (pages > 0)
        out_ << '[' << pages << ']';
    out_ << '[' << rows << "][" << cols << "] = {";
    const int count = std::max(pages, 1);
    for (int page = 0; page < count; ++page) {
        if (pages > 0)
            out_ << (page > 0 ? ", {" : "{");
        for (int r = 0; r < rows; ++r) {
            out_ << (r > 0 ? ",\n" : "\n");
            numbers(data, (std::size_t(page) * rows + r) * cols, std::size_t(cols), name,
                    pages > 0 ? "        " : "    ");
        }
        if (pages > 0)
            out_ << '}';
    }
    out_ << "};\n";
}

void Text::indices(const std::string& name, const std::vector<std::uint32_t>& values,
                   const std::string& comment) {
    const std::uint32_t top = values.empty() ? 0 : *std::max_element(values.begin(), values.end());
    const char* type = top <= 0xffu ? "uint8_t" : top <= 0xffffu ? "uint16_t" : "uint32_t";
    if (!comment.empty())
        out_ << "/* " << commentSafe(comment) << " */\n";
    out_ << "static const KW_ROM " << type << ' ' << upper_ << '_' << name << '[' << values.size()
         << "] = {";
    for (std::size_t i = 0; i < values.size(); ++i)
        out_ << (i % 16 == 0 ? "\n    " : " ") << values[i] << (i + 1 < values.size() ? "," : "");
    out_ << "\n};\n";
}

void Text::code(const std::string& text) {
    std::string s = text;
    for (const auto& [key, value] : {std::pair<std::string, std::string>{"@P@", lower_},
                                     std::pair<std::string, std::string>{"@U@", upper_}})
        for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at))
            s.replace(at, key.size(), value), at += value.size();
    out_ << s;
}

void Text::closing() {
    code("\n#endif /* @U@_MODEL_HEADER */\n");
}

} // namespace koopman::cheader
