#pragma once
#include <QString>

class QAbstractItemModel;

namespace kw {

/// Writes the Results table as CSV, Markdown, LaTeX or JSON (by the file's suffix), through
/// the report's format-neutral Table so the GUI and the CLI share one Markdown/LaTeX writer.
/// Rows go out in the model's order: pass ResultsPanel::shownModel() for the order shown.
/// JSON holds numbers as numbers (null where there is none) from each item's
/// ResultsPanel::ExportValueRole; the other formats hold the text shown.
/// Returns an empty string on success, else a message naming the file.
[[nodiscard]] QString exportResultsTable(const QAbstractItemModel& model, const QString& path);

} // namespace kw
