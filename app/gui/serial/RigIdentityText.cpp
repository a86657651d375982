#include "gui/serial/RigIdentityText.h"

#include <QObject>
#include <QStringList>

namespace kw {

namespace {

QString number(double v) {
    return QString::number(v, 'g', 6);
}

QString channels(const QString& title, const std::vector<koopman::protocol::ChannelLine>& list) {
    QStringList parts;
    for (const koopman::protocol::ChannelLine& c : list)
        parts << QStringLiteral("%1 %2–%3 %4")
                     .arg(QString::fromStdString(c.name), number(c.min), number(c.max),
                          QString::fromStdString(c.unit));
    return QStringLiteral("%1: %2").arg(title, parts.isEmpty() ? QObject::tr("none")
                                                               : parts.join(QStringLiteral(", ")));
}

// The `RIG` line's keys beyond the protocol's own, e.g. "fw=1.3" → "firmware 1.3".
QStringList extraKeys(const std::string& rigLine) {
    static const QStringList known{QStringLiteral("proto"),     QStringLiteral("name"),
                                   QStringLiteral("ts"),        QStringLiteral("inputs"),
                                   QStringLiteral("pressures"), QStringLiteral("outputs")};
    QStringList out;
    const QStringList fields = QString::fromStdString(rigLine).split(QLatin1Char(' '));
    for (int i = 1; i < fields.size(); ++i) {
        const QString key = fields[i].section(QLatin1Char('='), 0, 0);
        const QString value = fields[i].section(QLatin1Char('='), 1);
        if (key.isEmpty() || known.contains(key))
            continue;
        const bool firmware = key == QLatin1String("fw") || key == QLatin1String("firmware");
        out << (firmware ? QObject::tr("firmware %1").arg(value)
                         : QStringLiteral("%1 %2").arg(key, value));
    }
    return out;
}

} // namespace

QString describeRig(const koopman::protocol::RigDescription& rig) {
    const double ts = rig.identity.samplePeriod;
    QStringList head{QString::fromStdString(rig.identity.name),
                     QObject::tr("protocol %1").arg(rig.identity.proto)};
    head << extraKeys(rig.rigLine);
    head << QObject::tr("Ts %1 s (%2 Hz)").arg(number(ts), number(ts > 0 ? 1.0 / ts : 0.0));
    return QStringList{head.join(QStringLiteral(" · ")),
                       channels(QObject::tr("Inputs"), rig.inputs),
                       channels(QObject::tr("Pressures"), rig.pressures),
                       channels(QObject::tr("Outputs"), rig.outputs)}
        .join(QLatin1Char('\n'));
}

} // namespace kw
