#include "gui/serial/RecordingFolder.h"

#include <QDir>
#include <QFileInfo>

namespace kw {

QString rigFolderStem(const QString& rigName) {
    QString stem;
    for (const QChar c : rigName.trimmed()) {
        const bool keep = (c.isLetterOrNumber() && c.unicode() < 128) || c == QLatin1Char('-') ||
                          c == QLatin1Char('_');
        stem += keep ? c : QChar(u'-');
    }
    return stem.isEmpty() ? QStringLiteral("rig") : stem;
}

QString proposeRecordingFolder(const QString& current, const QString& rigName,
                               const QString& fallbackParent,
                               const std::function<bool(const QString&)>& fits) {
    const QFileInfo here(QDir::cleanPath(current));
    QString parent = here.absolutePath();
    if (current.trimmed().isEmpty() || !QFileInfo(parent).isWritable())
        parent = fallbackParent;
    const QString stem = rigFolderStem(rigName) + QStringLiteral("-recordings");
    for (int n = 1; n < 1000; ++n) {
        const QString name = n == 1 ? stem : QStringLiteral("%1-%2").arg(stem).arg(n);
        const QString candidate = QDir(parent).filePath(name);
        if (!QFileInfo::exists(candidate) || fits(candidate))
            return candidate;
    }
    return QDir(parent).filePath(stem); // a thousand misfits: the check explains this one
}

} // namespace kw
