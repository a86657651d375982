// The MATLAB import (libmatio underneath): train/val cell or struct arrays of t, u, y.
#include "FuzzSupport.h"

#include "koopman/data/SessionIo.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto file = kwfuzz::scratch() / "input.mat";
    kwfuzz::writeFile(file, kwfuzz::asView(data, size));
    return kwfuzz::expectOnlyDocumentedErrors([&] { (void)koopman::loadMatSession(file); });
}
