#include "serial/ByteTransport.h"

namespace kw::serial {

ByteTransport::ByteTransport(QObject* parent) : QObject(parent) {
    clock_.start();
}

ByteTransport::~ByteTransport() = default;

double ByteTransport::now() const {
    return static_cast<double>(clock_.nsecsElapsed()) * 1e-9;
}

} // namespace kw::serial
