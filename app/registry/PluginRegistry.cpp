#include "registry/PluginRegistry.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/plugin/BasisPlugin.h"
#include "koopman/plugin/ModelPlugin.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QJsonDocument>
#include <QLibrary>
#include <QLoggingCategory>
#include <QPluginLoader>

namespace kw {

namespace {

/// A plugin's metadata under the same depth and number caps as every JSON the workbench
/// reads (docs/hardening.md); an InputError names the plugin file.
nlohmann::json toNlohmann(const QJsonObject& object, const QString& path) {
    return koopman::parseJsonDocument(
        QJsonDocument(object).toJson(QJsonDocument::Compact).toStdString(),
        path.toStdString() + " (metadata)");
}

QString binaryDir() {
    // Without a QCoreApplication applicationDirPath() is empty; /proc/self/exe still tells.
    if (QCoreApplication::instance())
        return QCoreApplication::applicationDirPath();
    return QFileInfo(QStringLiteral("/proc/self/exe")).canonicalFilePath().section('/', 0, -2);
}

/// The built-in plugin folders, in search order. An installed binary (one with its install
/// folder `<bin>/../lib/koopman-workbench/plugins` next to it, as the .deb lays it out) uses
/// that folder only: the build tree it was compiled in may be gone, or hold another
/// version's plugins that would take the built-in ids first.
QStringList builtInDirs() {
    const QString installed = QDir::cleanPath(binaryDir() + QStringLiteral("/../") +
                                              QStringLiteral(KW_INSTALL_PLUGIN_SUBDIR));
    if (QFileInfo(installed).isDir())
        return {installed};
    return {QDir::cleanPath(QStringLiteral(KW_BUILD_PLUGIN_DIR)), installed};
}

} // namespace

void quietPluginLoaderLogging() {
    qunsetenv("QT_DEBUG_PLUGINS");
    QLoggingCategory::setFilterRules(QStringLiteral("qt.core.plugin.*.debug=false\n"
                                                    "qt.core.library.debug=false"));
}

PluginRegistry::PluginRegistry(QStringList extraDirs) : extraDirs_(std::move(extraDirs)) {}

PluginRegistry::~PluginRegistry() {
    // Interfaces point into the plugin instances; drop them before the loaders go. The
    // libraries stay mapped (QPluginLoader keeps them until process exit), which is what
    // we want: models created from a plugin may outlive the registry's entries.
    bases_.clear();
    models_.clear();
}

QStringList PluginRegistry::searchPath() const {
    QStringList dirs = extraDirs_;
    const QString env = qEnvironmentVariable("KOOPMAN_PLUGIN_PATH");
    if (!env.isEmpty())
        dirs += env.split(QLatin1Char(':'), Qt::SkipEmptyParts);
    dirs += builtInDirs();
    dirs.removeDuplicates();
    return dirs;
}

void PluginRegistry::load() {
    if (loaded_)
        return;
    loaded_ = true;
    const QStringList builtIns = builtInDirs();
    const QStringList dirs = searchPath();
    // Built-ins first, so that no folder of the user's can take their ids.
    for (const QString& dir : dirs)
        if (builtIns.contains(QDir::cleanPath(dir)))
            loadFolder(dir, true);
    for (const QString& dir : dirs)
        if (!builtIns.contains(QDir::cleanPath(dir)))
            loadFolder(dir, false);
}

void PluginRegistry::loadFolder(const QString& dir, bool builtIn) {
    if (QDir::isRelativePath(dir)) {
        reject(dir, QStringLiteral("relative plugin folder ignored (the working directory "
                                   "is never searched)"));
        return;
    }
    const QDir folder(dir);
    if (!folder.exists())
        return;
    const QFileInfoList files =
        folder.entryInfoList(QDir::Files | QDir::NoDotAndDotDot, QDir::Name);
    for (const QFileInfo& file : files)
        if (QLibrary::isLibrary(file.fileName()))
            loadFile(file.absoluteFilePath(), builtIn);
}

void PluginRegistry::reject(const QString& path, const QString& reason) {
    errors_.push_back({path, reason});
}

void PluginRegistry::loadFile(const QString& path, bool builtIn) {
    auto loader = std::make_unique<QPluginLoader>(path);
    // Metadata first: nothing of a plugin runs before its IID and API version are vetted.
    const QJsonObject raw = loader->metaData();
    if (raw.isEmpty()) {
        reject(path, QStringLiteral("not a Qt plugin (no metadata; missing symbols or not "
                                    "built with Q_PLUGIN_METADATA)"));
        return;
    }
    const QString iid = raw.value(QStringLiteral("IID")).toString();
    const bool isBasis = iid == QLatin1String(KOOPMAN_BASIS_PLUGIN_IID);
    const bool isModel = iid == QLatin1String(KOOPMAN_MODEL_PLUGIN_IID);
    if (!isBasis && !isModel) {
        reject(path, QStringLiteral("unknown interface IID '%1' (expected '%2' or '%3')")
                         .arg(iid, QLatin1String(KOOPMAN_BASIS_PLUGIN_IID),
                              QLatin1String(KOOPMAN_MODEL_PLUGIN_IID)));
        return;
    }
    koopman::PluginMetadata meta;
    try {
        meta = koopman::PluginMetadata::fromJson(
            toNlohmann(raw.value(QStringLiteral("MetaData")).toObject(), path));
    } catch (const koopman::InputError& e) {
        reject(path, QString::fromStdString(e.what()));
        return;
    }
    if (meta.apiVersion != koopman::kPluginApiVersion) {
        reject(path, QStringLiteral("plugin '%1' speaks API version %2, this build speaks %3")
                         .arg(QString::fromStdString(meta.id))
                         .arg(meta.apiVersion)
                         .arg(koopman::kPluginApiVersion));
        return;
    }
    if ((isBasis && meta.kind != "basis") || (isModel && meta.kind != "model")) {
        reject(path, QStringLiteral("metadata kind '%1' does not match the interface IID '%2'")
                         .arg(QString::fromStdString(meta.kind), iid));
        return;
    }
    auto& table = isBasis ? bases_ : models_;
    if (const auto it = table.find(meta.id); it != table.end()) {
        if (it->second.builtIn && !builtIn) {
            const QString line =
                QStringLiteral("plugin %1 has the %2 id '%3' of the built-in %4; the built-in "
                               "is used and %1 is skipped")
                    .arg(path, QString::fromStdString(meta.kind), QString::fromStdString(meta.id),
                         it->second.path);
            warnings_ << line;
            reject(path, QStringLiteral("%1 id '%2' is a built-in's (%3); a built-in is never "
                                        "replaced")
                             .arg(QString::fromStdString(meta.kind),
                                  QString::fromStdString(meta.id), it->second.path));
            return;
        }
        reject(path, QStringLiteral("duplicate %1 id '%2' (already loaded from %3)")
                         .arg(QString::fromStdString(meta.kind), QString::fromStdString(meta.id),
                              it->second.path));
        return;
    }
    QObject* instance = loader->instance();
    if (!instance) {
        reject(path, QStringLiteral("cannot load: %1").arg(loader->errorString()));
        return;
    }
    // The Qt interface is vetted here and only here; what the entry keeps is its plain
    // factory base.
    PluginEntry entry{meta, path, builtIn, nullptr, nullptr};
    if (isBasis)
        entry.basis = qobject_cast<koopman::BasisPlugin*>(instance);
    else
        entry.model = qobject_cast<koopman::ModelPlugin*>(instance);
    if (!entry.basis && !entry.model) {
        reject(path, QStringLiteral("instance does not implement the interface its IID names"));
        loader->unload();
        return;
    }
    table.emplace(meta.id, std::move(entry));
    loaders_.push_back(std::move(loader));
}

const PluginEntry* PluginRegistry::entry(const std::string& kind, const std::string& id) const {
    const auto& table = kind == "basis" ? bases_ : models_;
    const auto it = table.find(id);
    return it == table.end() ? nullptr : &it->second;
}

const koopman::BasisFactory* PluginRegistry::basis(const std::string& id) const {
    const PluginEntry* e = entry("basis", id);
    return e ? e->basis : nullptr;
}

const koopman::ModelFactory* PluginRegistry::model(const std::string& id) const {
    const PluginEntry* e = entry("model", id);
    return e ? e->model : nullptr;
}

std::vector<const PluginEntry*> PluginRegistry::entries(const std::string& kind) const {
    std::vector<const PluginEntry*> out;
    for (const auto& [id, e] : (kind == "basis" ? bases_ : models_))
        out.push_back(&e);
    return out;
}

std::string PluginRegistry::knownIds(const std::string& kind) const {
    std::string out;
    for (const auto& [id, e] : (kind == "basis" ? bases_ : models_))
        out += (out.empty() ? "" : ", ") + id;
    return out.empty() ? "none loaded" : out;
}

koopman::PluginLookup PluginRegistry::lookup() const {
    return {[this](const std::string& id) { return basis(id); },
            [this](const std::string& id) { return model(id); },
            [this](const std::string& kind) {
                std::vector<std::string> ids;
                for (const PluginEntry* e : entries(kind))
                    ids.push_back(e->metadata.id);
                return ids;
            },
            [this](const std::string& kind, const std::string& id) {
                const PluginEntry* e = entry(kind, id);
                return e ? &e->metadata : nullptr;
            }};
}

} // namespace kw
