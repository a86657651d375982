#include "serial/RigPorts.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSaveFile>
#include <QSerialPortInfo>
#include <QStandardPaths>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <unistd.h>

namespace kw::serial {

namespace {

bool processAlive(qint64 pid) {
    // EPERM: alive, but another user's.
    return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

bool isPty(const QString& path) {
    return path.startsWith(QLatin1String("/dev/pts/")) && QFileInfo::exists(path);
}

void add(QList<RigPort>& ports, const QString& path, const QString& description) {
    for (const RigPort& p : ports)
        if (p.path == path)
            return;
    ports.push_back({path, description});
}

} // namespace

QString rigAnnouncementFolder() {
    const QString fromEnv = qEnvironmentVariable("KOOPMAN_RIG_DIR");
    if (!fromEnv.isEmpty())
        return fromEnv;
    QString runtime = QStandardPaths::writableLocation(QStandardPaths::RuntimeLocation);
    if (runtime.isEmpty())
        runtime = QDir::tempPath();
    return runtime + QStringLiteral("/koopman-workbench/rigs");
}

QList<RigPort> availableRigPorts(const QString& announcements, const QString& linkFolder) {
    QList<RigPort> ports;
    QList<RigPort> onBoard; // /dev/ttyS*: the PC's own UARTs, rarely a rig: listed last
    for (const QSerialPortInfo& info : QSerialPortInfo::availablePorts())
        add(info.portName().startsWith(QLatin1String("ttyS")) ? onBoard : ports,
            info.systemLocation(), info.description());

    // Announced virtual rigs: "<pid>-<n>.rig" holding the device path and the rig's name.
    const QDir dir(announcements);
    for (const QFileInfo& f :
         dir.entryInfoList({QStringLiteral("*.rig")}, QDir::Files, QDir::Name)) {
        const qint64 pid = f.fileName().section(QLatin1Char('-'), 0, 0).toLongLong();
        QFile file(f.absoluteFilePath());
        if (!processAlive(pid) || !file.open(QIODevice::ReadOnly))
            continue;
        const QStringList lines = QString::fromUtf8(file.read(4096)).split(QLatin1Char('\n'));
        const QString path = lines.value(0).trimmed();
        if (isPty(path))
            add(ports, path, QStringLiteral("virtual rig %1").arg(lines.value(1).trimmed()));
    }

    // Links to ptys (socat pty,link=/tmp/ttyV0): listed under the link's own name.
    const QDir links(linkFolder);
    for (const QFileInfo& f :
         links.entryInfoList(QDir::System | QDir::Files | QDir::NoDotAndDotDot, QDir::Name)) {
        if (f.isSymLink() && isPty(f.canonicalFilePath()))
            add(ports, f.absoluteFilePath(),
                QStringLiteral("link to %1").arg(f.canonicalFilePath()));
    }
    for (const RigPort& p : onBoard)
        add(ports, p.path, p.description);
    return ports;
}

RigAnnouncement::RigAnnouncement(const QString& path, const QString& name, const QString& folder) {
    static std::atomic<int> counter{0};
    if (!QDir().mkpath(folder))
        return;
    const QString file = QStringLiteral("%1/%2-%3.rig")
                             .arg(folder)
                             .arg(static_cast<qint64>(::getpid()))
                             .arg(counter++);
    QSaveFile out(file);
    if (!out.open(QIODevice::WriteOnly))
        return;
    out.write((path + QLatin1Char('\n') + name + QLatin1Char('\n')).toUtf8());
    if (out.commit())
        file_ = file;
}

RigAnnouncement::~RigAnnouncement() {
    if (!file_.isEmpty())
        QFile::remove(file_);
}

} // namespace kw::serial
