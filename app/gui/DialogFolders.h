#pragma once
#include <QString>

namespace kw {

/// @brief The folders the file dialogs start in, kept between runs (QSettings, as
/// docs/user-guide.md says): exports (plots, tables, models, report folders) start where the
/// last export went, workspaces where the last workspace was saved or opened.
namespace dialogFolders {

enum class Kind { Export, Workspace };

/// `fileName` inside the remembered folder of `kind` (the home folder the first time).
[[nodiscard]] QString startPath(Kind kind, const QString& fileName = {});
/// Remembers the folder of `chosen` (a file, or a folder when `isFolder`) for `kind`; an
/// empty path (the dialog was cancelled) changes nothing.
void remember(Kind kind, const QString& chosen, bool isFolder = false);

} // namespace dialogFolders
} // namespace kw
