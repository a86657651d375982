#pragma once
/// @file GuiFixture.h
/// @brief The main-window fixture the GUI suites share: the build tree's plugins loaded, a
/// MainWindow on them, shown at a given size, with a session open.
#include "gui/MainWindow.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/ResultsPanel.h"
#include "registry/PluginRegistry.h"

#include "TestSupport.h"

#include <QSignalSpy>
#include <QSize>
#include <QStandardPaths>
#include <QString>
#include <QStringList>
#include <QtTest>

#include <algorithm>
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

/// A wait bound that still means "hung", not "slow": sanitized builds run 2–5x slower, and
/// tests/CMakeLists.txt passes the factor it scales CTest's timeouts by.
[[nodiscard]] inline int scaledWaitMs(int ms) {
    return ms * std::max(1, qEnvironmentVariableIntValue("KW_TEST_TIMEOUT_SCALE"));
}

/// Sets the sweep grid of `window`'s model setup: `bases` × `models` × degrees lo…hi.
inline void setSweepGrid(kw::MainWindow& window, const QStringList& bases,
                         const QStringList& models, int lo, int hi) {
    kw::ModelSetupPanel* setup = window.modelSetupPanel();
    setup->setSweepBases(bases);
    setup->setSweepModels(models);
    setup->setSweepDegrees(lo, hi);
}

/// Sets the grid, runs the sweep and waits for it (5 minutes at most, scaled under the
/// sanitizers). True when it finished and its results are in the results panel.
[[nodiscard]] inline bool runSweep(kw::MainWindow& window, const QStringList& bases,
                                   const QStringList& models, int lo, int hi) {
    setSweepGrid(window, bases, models, lo, hi);
    QSignalSpy done(&window, &kw::MainWindow::jobFinished);
    window.runSweep();
    return done.wait(scaledWaitMs(300000)) && window.resultsPanel()->lastSweep() != nullptr;
}

} // namespace kwtest
