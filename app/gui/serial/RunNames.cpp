#include "gui/serial/RunNames.h"

#include <QDir>
#include <QFileInfo>

namespace kw {

bool runNameFree(const QString& name, const QStringList& taken, const QString& sessionFolder) {
    if (taken.contains(name))
        return false;
    return sessionFolder.isEmpty() ||
           !QFileInfo::exists(
               QDir(sessionFolder).filePath(QStringLiteral("runs/%1.csv").arg(name)));
}

QString nextFreeRunName(const QString& current, const QStringList& taken,
                        const QString& sessionFolder) {
    if (current.isEmpty() || runNameFree(current, taken, sessionFolder))
        return current;
    int digits = 0;
    while (digits < current.size() && current[current.size() - 1 - digits].isDigit())
        ++digits;
    QString stem = current.left(current.size() - digits);
    int width = digits;
    qlonglong n = digits > 0 ? current.right(digits).toLongLong() : 1;
    if (digits == 0 || digits > 9) { // no number (or one too long to count on): start one
        stem = current + QLatin1Char('-');
        width = 2;
        n = 1;
    }
    for (int tries = 0; tries < 100000; ++tries) {
        const QString candidate = stem + QStringLiteral("%1").arg(++n, width, 10, QLatin1Char('0'));
        if (runNameFree(candidate, taken, sessionFolder))
            return candidate;
    }
    return current;
}

} // namespace kw
