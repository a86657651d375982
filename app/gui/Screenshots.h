#pragma once
#include <QString>

namespace kw {

class MainWindow;

/// Saves a PNG of the window as it is (its current size) and of each panel into `folder`:
/// window.png, session.png, model-setup.png, results.png, log.png and plots-N.png for each
/// tab of the plots (docs/user-guide.md's images). Returns "" or an error naming the file.
[[nodiscard]] QString saveWindowScreenshots(MainWindow& window, const QString& folder);

} // namespace kw
