#include "gui/ResultsExport.h"

#include "gui/panels/ResultsPanel.h"

#include "koopman/data/SessionIo.h"
#include "report/Table.h"

#include <QFileInfo>
#include <QAbstractItemModel>
#include <nlohmann/json.hpp>

namespace kw {

namespace {

Table toTable(const QAbstractItemModel& model) {
    Table t;
    t.id = "Results";
    t.caption = "Every fit of the workbench session";
    for (int c = 0; c < model.columnCount(); ++c)
        t.header.push_back(model.headerData(c, Qt::Horizontal).toString().toStdString());
    for (int r = 0; r < model.rowCount(); ++r) {
        std::vector<std::string> row;
        for (int c = 0; c < model.columnCount(); ++c)
            row.push_back(model.data(model.index(r, c)).toString().toStdString());
        t.rows.push_back(row);
    }
    return t;
}

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos)
        return s;
    std::string q = "\"";
    for (char ch : s)
        q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
}

// An item's value for JSON: numbers as numbers, a missing number as null, Best as a bool.
nlohmann::json jsonValue(const QAbstractItemModel& model, int r, int c) {
    const QVariant v = model.data(model.index(r, c), ResultsPanel::ExportValueRole);
    if (!v.isValid()) // a model that knows no export values: its text
        return model.data(model.index(r, c)).toString().toStdString();
    if (v.isNull())
        return nullptr;
    switch (v.typeId()) {
    case QMetaType::Double:
    case QMetaType::Float:
        return v.toDouble();
    case QMetaType::Int:
    case QMetaType::LongLong:
        return v.toLongLong();
    case QMetaType::Bool:
        return v.toBool();
    default:
        return v.toString().toStdString();
    }
}

} // namespace

QString exportResultsTable(const QAbstractItemModel& model, const QString& path) {
    const Table table = toTable(model);
    const QString suffix = QFileInfo(path).suffix().toLower();
    std::string text;
    if (suffix == QLatin1String("csv")) {
        for (std::size_t c = 0; c < table.header.size(); ++c)
            text += (c ? "," : "") + csvField(table.header[c]);
        text += '\n';
        for (const auto& row : table.rows) {
            for (std::size_t c = 0; c < row.size(); ++c)
                text += (c ? "," : "") + csvField(row[c]);
            text += '\n';
        }
    } else if (suffix == QLatin1String("md")) {
        text = toMarkdown(table);
    } else if (suffix == QLatin1String("tex")) {
        text = toLatex(table);
    } else if (suffix == QLatin1String("json")) {
        nlohmann::json rows = nlohmann::json::array();
        for (int r = 0; r < model.rowCount(); ++r) {
            nlohmann::json o = nlohmann::json::object();
            for (int c = 0; c < model.columnCount(); ++c)
                o[table.header[std::size_t(c)]] = jsonValue(model, r, c);
            rows.push_back(o);
        }
        text = nlohmann::json{{"results", rows}}.dump(2) + "\n";
    } else {
        return QObject::tr("%1: unknown table format '%2' (csv, md, tex or json)").arg(path, suffix);
    }
    try {
        koopman::writeFileAtomically(path.toStdString(), text);
    } catch (const std::exception& e) {
        return QString::fromStdString(e.what());
    }
    return {};
}

} // namespace kw
