#pragma once
/// @file GuiFixture.h
/// @brief The main-window fixture the GUI suites share: the build tree's plugins loaded, a
/// MainWindow on them, shown at a given size, with a session open.
#include "gui/MainWindow.h"
#include "registry/PluginRegistry.h"

#include "TestSupport.h"

#include <QSize>
#include <QStandardPaths>
#include <QString>
#include <QStringList>
#include <QtTest>

#include <memory>

namespace kwtest {

/// The pendulum conformance session (tests/data/conformance/pendulum-session).
[[nodiscard]] inline QString pendulumSession() {
    return QString::fromStdString((dataDir() / "conformance" / "pendulum-session").string());
}

/// The plugins of the build tree (KW_PLUGIN_DIR), loaded. QStandardPaths goes to test mode
/// first, so a suite never reads or writes the user's settings.
[[nodiscard]] inline std::unique_ptr<kw::PluginRegistry> loadPlugins() {
    QStandardPaths::setTestModeEnabled(true);
    auto registry = std::make_unique<kw::PluginRegistry>(QStringList{QStringLiteral(KW_PLUGIN_DIR)});
    registry->load();
    return registry;
}

/// A MainWindow on `registry` with `session` open (none when empty), resized to `size`,
/// shown and exposed (left hidden when `size` is empty). Null when the window was not
/// exposed or the session did not open: check it with QVERIFY.
[[nodiscard]] inline std::unique_ptr<kw::MainWindow>
openWindow(kw::PluginRegistry& registry, const QString& session = pendulumSession(),
           QSize size = QSize(1366, 768)) {
    auto window = std::make_unique<kw::MainWindow>(registry);
    if (!size.isEmpty()) {
        window->resize(size);
        window->show();
        if (!QTest::qWaitForWindowExposed(window.get()))
            return nullptr;
    }
    if (!session.isEmpty() && !window->openPath(session))
        return nullptr;
    return window;
}

} // namespace kwtest
