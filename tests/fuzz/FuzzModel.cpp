// A saved model (CONTRACT.md "Saved model"), read with the core's own factories: the JSON
// reader, the schema of every plugin's parameters and the matrices' shapes.
#include "FuzzSupport.h"

#include "CoreFactories.h"
#include "koopman/evaluation/SavedModel.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const koopman::PluginLookup plugins = kwtest::coreLookup();
    const auto file = kwfuzz::scratch() / "MODEL.json";
    kwfuzz::writeFile(file, kwfuzz::asView(data, size));
    return kwfuzz::expectOnlyDocumentedErrors(
        [&] { (void)koopman::loadSavedModelFile(file, plugins); });
}
