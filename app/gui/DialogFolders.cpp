#include "gui/DialogFolders.h"

#include <QDir>
#include <QFileInfo>
#include <QSettings>

namespace kw::dialogFolders {

namespace {

QString key(Kind kind) {
    return kind == Kind::Export ? QStringLiteral("dialogs/exportDirectory")
                                : QStringLiteral("dialogs/workspaceDirectory");
}

} // namespace

QString startPath(Kind kind, const QString& fileName) {
    QString folder = QSettings().value(key(kind)).toString();
    if (folder.isEmpty() || !QFileInfo(folder).isDir())
        folder = QDir::homePath();
    return fileName.isEmpty() ? folder : QDir(folder).filePath(fileName);
}

void remember(Kind kind, const QString& chosen, bool isFolder) {
    if (chosen.isEmpty())
        return;
    const QFileInfo info(chosen);
    QSettings().setValue(key(kind), isFolder ? info.absoluteFilePath() : info.absolutePath());
}

} // namespace kw::dialogFolders
