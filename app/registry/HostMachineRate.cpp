#include "registry/HostMachineRate.h"

#include <QDir>
#include <QStandardPaths>

#include <mutex>

namespace kw {

namespace {

std::mutex& rateMutex() {
    static std::mutex mutex;
    return mutex;
}

std::optional<koopman::MachineRate>& processRate() {
    static std::optional<koopman::MachineRate> rate;
    return rate;
}

} // namespace

QString machineRateCacheFile() {
    QString base = QStandardPaths::writableLocation(QStandardPaths::GenericCacheLocation);
    if (base.isEmpty())
        base = QDir::tempPath();
    return base + QStringLiteral("/koopman-workbench/machine-rate.json");
}

koopman::MachineRate hostMachineRate() {
    const std::lock_guard<std::mutex> lock(rateMutex());
    if (!processRate())
        processRate() = koopman::machineRate(machineRateCacheFile().toStdString());
    return *processRate();
}

std::optional<koopman::MachineRate> knownHostMachineRate() {
    {
        const std::lock_guard<std::mutex> lock(rateMutex());
        if (processRate())
            return processRate();
    }
    // Without measuring: only the environment and the cache file can answer.
    const koopman::MachineRate rate =
        koopman::knownMachineRate(machineRateCacheFile().toStdString());
    if (rate.source == "nominal")
        return std::nullopt;
    return rate;
}

} // namespace kw
