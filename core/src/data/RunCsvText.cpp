#include "RunCsvText.h"

#include "NumberText.h"

namespace koopman::detail {

std::vector<std::string> runCsvColumns(const Session& session) {
    std::vector<std::string> names{"t"};
    for (const ChannelList* list : {&session.inputs, &session.outputs, &session.aux})
        for (const Channel& c : *list)
            names.push_back(c.name);
    return names;
}

std::string runCsvHeaderLine(const Session& session) {
    std::string line;
    for (const std::string& name : runCsvColumns(session))
        line += (line.empty() ? "" : ",") + name;
    return line + "\n";
}

void appendRunCsvRow(std::string& out, double t, const double* values, std::size_t count) {
    appendNumber(out, t);
    for (std::size_t i = 0; i < count; ++i) {
        out += ',';
        appendNumber(out, values[i]);
    }
    out += '\n';
}

} // namespace koopman::detail
