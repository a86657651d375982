#include "gui/ViewMenu.h"

#include <QAction>
#include <QDockWidget>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QTabWidget>

namespace kw {

QString withMnemonic(const QString& text, QString& used) {
    for (int i = 0; i < text.size(); ++i) {
        const QChar c = text[i].toLower();
        if (c.isLetter() && !used.contains(c)) {
            used += c;
            return text.left(i) + QLatin1Char('&') + text.mid(i);
        }
    }
    return text;
}

void addViewMenu(QMainWindow& window, QTabWidget* plotTabs) {
    QMenu* view = window.menuBar()->addMenu(QObject::tr("&View"));
    QString used = QStringLiteral("g"); // "Go to panel"
    for (int i = 0; i < plotTabs->count() && i < 9; ++i) {
        QAction* a =
            view->addAction(withMnemonic(plotTabs->tabText(i).remove(QLatin1Char('&')), used));
        a->setShortcut(QKeySequence(QStringLiteral("Ctrl+%1").arg(i + 1)));
        QObject::connect(a, &QAction::triggered, plotTabs, [plotTabs, i] {
            plotTabs->setCurrentIndex(i);
            plotTabs->currentWidget()->setFocus(Qt::ShortcutFocusReason);
        });
    }
    view->addSeparator();
    QMenu* go = view->addMenu(QObject::tr("&Go to panel"));
    QString usedInGo;
    int n = 0;
    for (QDockWidget* dock : window.findChildren<QDockWidget*>()) {
        if (++n > 9)
            break;
        QAction* a = go->addAction(withMnemonic(dock->windowTitle(), usedInGo));
        a->setShortcut(QKeySequence(QStringLiteral("Alt+%1").arg(n)));
        QObject::connect(a, &QAction::triggered, dock, [dock] {
            dock->show();
            dock->raise();
            // The first widget of the dock that takes the keyboard (a table, a combo box).
            for (QWidget* w : dock->findChildren<QWidget*>())
                if (w->isVisible() && w->isEnabled() && (w->focusPolicy() & Qt::TabFocus)) {
                    w->setFocus(Qt::ShortcutFocusReason);
                    break;
                }
        });
    }
}

} // namespace kw
