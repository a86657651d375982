// Keyboard access, offscreen: every menu title and every menu entry has a mnemonic, unique in
// its menu; no two actions or shortcuts share a key sequence; the frequent actions have
// shortcuts; the View menu reaches every plot tab and every panel; Esc is the emergency stop
// except where it closes a popup.
#include "gui/MainWindow.h"
#include "gui/ViewMenu.h"
#include "gui/panels/PlotsPanel.h"
#include "registry/PluginRegistry.h"

#ifdef KW_HAVE_SERIAL
#include "gui/serial/SerialPanel.h"
#endif

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QMenu>
#include <QMenuBar>
#include <QShortcut>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTableView>
#include <QtTest>

#include <map>

namespace {

/// The letter after the single '&' of `text` ("&&" is a literal ampersand), or a null QChar.
QChar mnemonicOf(const QString& text) {
    for (int i = 0; i + 1 < text.size(); ++i) {
        if (text[i] != QLatin1Char('&'))
            continue;
        if (text[i + 1] == QLatin1Char('&')) {
            ++i;
            continue;
        }
        return text[i + 1].toLower();
    }
    return {};
}

} // namespace

class KeyboardAccessTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    std::unique_ptr<kw::MainWindow> window_;

    void checkMenu(QMenu* menu, const QString& where) {
        std::map<QChar, QString> letters;
        for (QAction* a : menu->actions()) {
            if (a->isSeparator())
                continue;
            const QChar m = mnemonicOf(a->text());
            QVERIFY2(!m.isNull(),
                     qPrintable(QStringLiteral("%1 → '%2' has no mnemonic").arg(where, a->text())));
            QVERIFY2(!letters.count(m), qPrintable(QStringLiteral("%1: '%2' and '%3' share Alt+%4")
                                                       .arg(where, a->text(), letters[m], m)));
            letters[m] = a->text();
            if (a->menu())
                checkMenu(a->menu(), where + QStringLiteral(" → ") + a->text());
        }
    }

private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QSettings().setValue(QStringLiteral("recentFiles"),
                             QStringList{QStringLiteral("/tmp/a&b"), QStringLiteral("/tmp/c")});
        registry_ =
            std::make_unique<kw::PluginRegistry>(QStringList{QStringLiteral(KW_PLUGIN_DIR)});
        registry_->load();
        window_ = std::make_unique<kw::MainWindow>(*registry_);
        window_->show();
    }

    void everyMenuAndEntryHasAMnemonic() {
        std::map<QChar, QString> titles;
        const QList<QAction*> menus = window_->menuBar()->actions();
        QVERIFY(menus.size() >= 4);
        for (QAction* a : menus) {
            QVERIFY2(a->text().contains(QLatin1Char('&')), qPrintable(a->text()));
            const QChar m = mnemonicOf(a->text());
            QVERIFY2(!titles.count(m), qPrintable(a->text()));
            titles[m] = a->text();
            QVERIFY(a->menu());
            checkMenu(a->menu(), a->text());
        }
    }

    void shortcutsAreUniqueAndTheFrequentOnesHaveOne() {
        std::map<QString, QString> owners;
        const auto claim = [&owners](const QKeySequence& key, const QString& who) {
            if (key.isEmpty())
                return;
            const QString k = key.toString(QKeySequence::PortableText);
            QVERIFY2(!owners.count(k),
                     qPrintable(QStringLiteral("%1: %2 and %3").arg(k, owners[k], who)));
            owners[k] = who;
        };
        for (QAction* a : window_->findChildren<QAction*>())
            for (const QKeySequence& key : a->shortcuts())
                claim(key, a->text());
        for (QShortcut* s : window_->findChildren<QShortcut*>())
            claim(s->key(), s->objectName());
        for (const char* key : {"F5", "F6", "Ctrl+.", "Ctrl+O", "Ctrl+Q", "Ctrl+Shift+S", "Ctrl+E",
                                "Ctrl+Shift+E", "Ctrl+Shift+R", "Ctrl+1", "Ctrl+2", "Alt+1"})
            QVERIFY2(owners.count(QString::fromLatin1(key)), key);
    }

    void theViewMenuReachesEveryTabAndPanel() {
        QTabWidget* tabs = window_->plotsPanel()->tabs();
        QMenu* view = nullptr;
        for (QAction* a : window_->menuBar()->actions())
            if (a->text() == QStringLiteral("&View"))
                view = a->menu();
        QVERIFY(view);
        for (int i = 0; i < tabs->count(); ++i) {
            QAction* show = nullptr;
            for (QAction* a : view->actions())
                if (a->shortcut() == QKeySequence(QStringLiteral("Ctrl+%1").arg(i + 1)))
                    show = a;
            QVERIFY(show);
            QCOMPARE(QString(show->text()).remove(QLatin1Char('&')), tabs->tabText(i));
            tabs->setCurrentIndex(i == 0 ? 1 : 0);
            show->trigger();
            QCOMPARE(tabs->currentIndex(), i);
        }
        int docks = 0;
        for (QDockWidget* dock : window_->findChildren<QDockWidget*>()) {
            ++docks;
            QAction* go = nullptr;
            for (QAction* a : window_->findChildren<QAction*>())
                if (a->shortcut() == QKeySequence(QStringLiteral("Alt+%1").arg(docks)))
                    go = a;
            QVERIFY2(go, qPrintable(dock->windowTitle()));
            QCOMPARE(QString(go->text()).remove(QLatin1Char('&')), dock->windowTitle());
            dock->hide();
            go->trigger();
            QVERIFY(dock->isVisible());
        }
        QVERIFY(docks >= 4);
    }

    // Esc is the emergency stop from anywhere in the window — but Esc that closes an open
    // list (a combo box's popup has the keyboard) only closes it: a recording going on must
    // not end because a list was dismissed.
    void escapeStopsTheRigUnlessItClosesAPopup() {
#ifdef KW_HAVE_SERIAL
        window_->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        auto* serial = window_->findChild<kw::SerialPanel*>(QStringLiteral("serialPanel"));
        QVERIFY(serial);
        QSignalSpy said(serial, &kw::SerialPanel::message);
        auto* table = window_->findChild<QTableView*>();
        QVERIFY(table);
        table->setFocus();
        QTest::keyClick(table, Qt::Key_Escape);
        QCOMPARE(said.count(), 1);
        QVERIFY2(said.at(0).at(0).toString().contains(QStringLiteral("EMERGENCY STOP")),
                 qPrintable(said.at(0).at(0).toString()));

        QComboBox* combo = nullptr;
        for (QComboBox* c : window_->findChildren<QComboBox*>())
            if (!combo && c->isVisible() && c->isEnabled())
                combo = c;
        QVERIFY(combo);
        combo->showPopup();
        QTRY_VERIFY(QApplication::activePopupWidget());
        QTest::keyClick(QApplication::activePopupWidget(), Qt::Key_Escape);
        QTRY_VERIFY(!QApplication::activePopupWidget()); // closed
        QCOMPARE(said.count(), 1);                        // and nothing more
#else
        QSKIP("built without the serial panel");
#endif
    }

    void mnemonicsSkipLettersTaken() {
        QString used = QStringLiteral("s");
        QCOMPARE(kw::withMnemonic(QStringLiteral("Session"), used), QStringLiteral("S&ession"));
        QCOMPARE(kw::withMnemonic(QStringLiteral("Serial"), used), QStringLiteral("Se&rial"));
        QCOMPARE(used, QStringLiteral("ser"));
        QCOMPARE(kw::withMnemonic(QStringLiteral("12"), used), QStringLiteral("12"));
    }
};

QTEST_MAIN(KeyboardAccessTest)
#include "KeyboardAccessTest.moc"
