// The plain-CSV import (CONTRACT.md "Also opened directly"): one file, time first, the
// input and output columns chosen by name.
#include "FuzzSupport.h"

#include "koopman/data/SessionIo.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto file = kwfuzz::scratch() / "input.csv";
    kwfuzz::writeFile(file, kwfuzz::asView(data, size));
    koopman::CsvColumns columns;
    columns.inputs = {"u"};
    columns.outputs = {"y"};
    return kwfuzz::expectOnlyDocumentedErrors(
        [&] { (void)koopman::loadCsvSession(file, columns); });
}
