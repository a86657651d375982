#pragma once
#include <QString>

class QCustomPlot;

namespace kw {

/// The resolution a plot on screen has: width x height logical pixels at this many dots per
/// inch (Qt's logical DPI).
inline constexpr int kScreenDpi = 96;

/// Saves a plot as PNG, PDF or SVG (by the file's suffix) laid out at width x height logical
/// pixels. A PNG is rendered at `dpi` (e.g. 300 for print: width·dpi/96 pixels wide, the
/// resolution stored in the file); PDF and SVG are vector output. Returns an empty string
/// on success, else a message naming the file.
/// The PNG resolution Export → Current plot offers first: the last one chosen (QSettings
/// "export/pngDpi"), 300 dpi before any choice; always within 36 … 1200.
[[nodiscard]] int rememberedPngDpi();
/// Remembers `dpi` for the next export (clamped to 36 … 1200).
void rememberPngDpi(int dpi);

[[nodiscard]] QString exportPlot(QCustomPlot* plot, const QString& path, int width, int height,
                                 int dpi = kScreenDpi);

} // namespace kw
