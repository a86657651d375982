#include "NumberText.h"

#include "koopman/data/SafeInput.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace koopman::detail {

std::string_view trimBlanks(std::string_view text) {
    const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
    while (!text.empty() && blank(text.front()))
        text.remove_prefix(1);
    while (!text.empty() && blank(text.back()))
        text.remove_suffix(1);
    return text;
}

NumberStatus parseNumber(std::string_view text, double& value) {
    text = trimBlanks(text);
    if (text.empty())
        return NumberStatus::Empty;
    std::string_view digits = text;
    if (digits.front() == '+')
        digits.remove_prefix(1);
    const char* end = digits.data() + digits.size();
    const auto result = std::from_chars(digits.data(), end, value);
    if (result.ec == std::errc::result_out_of_range)
        return NumberStatus::OutOfRange;
    if (result.ec != std::errc() || result.ptr != end)
        return NumberStatus::NotANumber;
    if (std::isnan(value))
        return NumberStatus::NaN;
    if (std::isinf(value))
        return NumberStatus::Infinite;
    return NumberStatus::Ok;
}

std::string describeBadNumber(NumberStatus status, std::string_view text) {
    const std::string quoted = "'" + printable(trimBlanks(text), kMaxQuotedChars) + "'";
    switch (status) {
    case NumberStatus::Ok:
        return "a valid number";
    case NumberStatus::Empty:
        return "empty cell (missing value)";
    case NumberStatus::NotANumber:
        return "not a number " + quoted;
    case NumberStatus::NaN:
        return "missing value " + quoted + " (NaN)";
    case NumberStatus::Infinite:
        return "infinite value " + quoted;
    case NumberStatus::OutOfRange:
        return "value " + quoted + " is out of the range of a double";
    }
    return "bad value " + quoted;
}

void appendNumber(std::string& out, double value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.append(buffer, result.ptr);
}

std::string formatNumber(double value) {
    std::string s;
    appendNumber(s, value);
    return s;
}

} // namespace koopman::detail
