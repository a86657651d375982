#pragma once
/// @file PluginRegistry.h
/// @brief Finds, vets and loads the basis and model plugins (QPluginLoader), and hands
/// them out as the core's plain BasisFactory / ModelFactory.
#include "koopman/evaluation/FitRunner.h"
#include "koopman/lifting/BasisFactory.h"
#include "koopman/models/ModelFactory.h"
#include "koopman/schema/PluginMetadata.h"

#include <QString>
#include <QStringList>

#include <map>
#include <memory>
#include <string>
#include <vector>

class QPluginLoader;

namespace kw {

/// @brief A plugin that was skipped, and why (wrong IID, API mismatch, duplicate id, …).
struct PluginLoadError {
    QString path;
    QString reason;
};

/// @brief A plugin that loaded: its metadata, its file and the plain factory its Qt
/// interface is (the engine never sees the Qt side).
struct PluginEntry {
    koopman::PluginMetadata metadata;
    QString path;
    bool builtIn = false; ///< from the build tree's or the install folder's plugins
    const koopman::BasisFactory* basis = nullptr; ///< set for kind "basis"
    const koopman::ModelFactory* model = nullptr; ///< set for kind "model"
};

/// @brief One registry of plugins, typed by kind and keyed by id.
///
/// Search order (first found wins; a later plugin with an id already taken is skipped as a
/// duplicate): the directories given to the constructor (`--plugin-dir`), the entries of
/// KOOPMAN_PLUGIN_PATH, the build tree's plugins/ folder, and the install folder next to the
/// binary (`<bin>/../lib/koopman-workbench/plugins`); an installed binary (that folder
/// exists) leaves the build tree out. Never the working directory: a relative entry is
/// resolved against nothing and skipped.
///
/// A built-in (a plugin of the last two folders) is never replaced: the built-in folders are
/// loaded first, and a plugin elsewhere with a built-in's id is skipped, with a warning
/// naming both files (warnings(); the CLI prints it on stderr, `plugins` lists it).
class PluginRegistry {
public:
    explicit PluginRegistry(QStringList extraDirs = {});
    ~PluginRegistry();
    PluginRegistry(const PluginRegistry&) = delete;
    PluginRegistry& operator=(const PluginRegistry&) = delete;

    /// Scans the search path once; safe to call again (reloads nothing already loaded).
    void load();

    [[nodiscard]] const koopman::BasisFactory* basis(const std::string& id) const;
    [[nodiscard]] const koopman::ModelFactory* model(const std::string& id) const;
    [[nodiscard]] const PluginEntry* entry(const std::string& kind, const std::string& id) const;
    /// Loaded plugins of one kind ("basis" or "model"), sorted by id.
    [[nodiscard]] std::vector<const PluginEntry*> entries(const std::string& kind) const;
    [[nodiscard]] const std::vector<PluginLoadError>& errors() const { return errors_; }
    /// One line per plugin that tried to take a built-in's id (docs/hardening.md).
    [[nodiscard]] const QStringList& warnings() const { return warnings_; }
    /// The folders searched, in order (existing or not).
    [[nodiscard]] QStringList searchPath() const;
    /// A lookup for runFit/Sweep that stays valid as long as this registry lives.
    [[nodiscard]] koopman::PluginLookup lookup() const;
    /// Comma-separated ids of one kind, for "unknown basis 'x' (known: …)" messages.
    [[nodiscard]] std::string knownIds(const std::string& kind) const;

private:
    void loadFile(const QString& path, bool builtIn);
    void loadFolder(const QString& dir, bool builtIn);
    void reject(const QString& path, const QString& reason);

    QStringList extraDirs_;
    bool loaded_ = false;
    std::vector<std::unique_ptr<QPluginLoader>> loaders_;
    std::map<std::string, PluginEntry> bases_;
    std::map<std::string, PluginEntry> models_;
    std::vector<PluginLoadError> errors_;
    QStringList warnings_;
};

/// Keeps Qt's plugin loader quiet: QT_DEBUG_PLUGINS (set in the environment for another Qt
/// program) turns on its `qt.core.plugin.loader` debug lines, which would then follow every
/// command's output on stderr and break the one-line error rule. Call first thing in main,
/// before any Qt object exists. An explicit QT_LOGGING_RULES still wins (Qt reads it last).
void quietPluginLoaderLogging();

} // namespace kw
