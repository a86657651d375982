// A session folder: the input up to its first NUL byte is session.json, the rest the run
// file runs/run-001.csv that a session.json of the seed corpus names (so both the JSON
// reader and the run CSV reader, with its roles, splits and gaps, are reached).
#include "FuzzSupport.h"

#include "koopman/data/SessionIo.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view all = kwfuzz::asView(data, size);
    const std::size_t nul = all.find('\0');
    const std::string_view json = all.substr(0, nul);
    const std::string_view csv = nul == std::string_view::npos ? std::string_view{}
                                                               : all.substr(nul + 1);
    const auto folder = kwfuzz::scratch() / "session";
    std::filesystem::create_directories(folder / "runs");
    kwfuzz::writeFile(folder / "session.json", json);
    kwfuzz::writeFile(folder / "runs" / "run-001.csv", csv);
    return kwfuzz::expectOnlyDocumentedErrors([&] { (void)koopman::loadSession(folder); });
}
