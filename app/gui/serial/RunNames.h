#pragma once
/// @file RunNames.h
/// @brief The name the Serial panel proposes for the next run: the one typed if it is free,
/// otherwise the same stem with the next free number (rec-01 → rec-02 → rec-03 …).
#include <QString>
#include <QStringList>

namespace kw {

/// True when `name` is neither a run of the session (`taken`) nor a file runs/<name>.csv in
/// `sessionFolder` (a recording never overwrites one).
[[nodiscard]] bool runNameFree(const QString& name, const QStringList& taken,
                               const QString& sessionFolder);

/// `current` when free; otherwise its stem (the name without its trailing digits) with the
/// smallest higher number that is free, as wide as the old one (rec-01 → rec-02, take9 →
/// take10); a name without digits gets "-02", "-03" … ("arm" → "arm-02").
[[nodiscard]] QString nextFreeRunName(const QString& current, const QStringList& taken,
                                      const QString& sessionFolder);

} // namespace kw
