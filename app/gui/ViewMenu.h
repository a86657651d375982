#pragma once
#include <QString>

class QMainWindow;
class QTabWidget;

namespace kw {

/// `text` with a mnemonic ('&') before its first letter not in `used` (case-insensitive),
/// which gains that letter; `text` unchanged when every letter is taken.
[[nodiscard]] QString withMnemonic(const QString& text, QString& used);

/// Adds the View menu to `window`'s menu bar: one action per tab of `plotTabs` (Ctrl+1 …
/// Ctrl+9) that shows it, and a "Go to panel" submenu with one action per dock widget (Alt+1
/// … Alt+9) that shows and raises the dock and puts the keyboard focus in it — so every
/// panel is reachable without the mouse.
void addViewMenu(QMainWindow& window, QTabWidget* plotTabs);

} // namespace kw
