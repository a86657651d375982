#pragma once
/// @file RigPorts.h
/// @brief Where a rig can be reached: the serial ports the system lists (USB, on-board), the
/// pseudo-terminals that running virtual rigs announced (`koopman-cli rig --pty`), and
/// symbolic links in /tmp to pseudo-terminals (what `socat pty,link=/tmp/…` makes). The
/// system's port list never holds a pty, so without the announcements a virtual rig's
/// /dev/pts/N could only be typed in.
#include <QList>
#include <QString>

namespace kw::serial {

/// One place to connect to.
struct RigPort {
    QString path;        ///< what SerialPortTransport opens (/dev/ttyACM0, /dev/pts/4)
    QString description; ///< for the user ("Arduino Mega 2560", "virtual rig soft2d-virtual")
};

/// The folder where running virtual rigs announce their pty: $KOOPMAN_RIG_DIR when set, else
/// `koopman-workbench/rigs` in the user's runtime folder (QStandardPaths::RuntimeLocation).
[[nodiscard]] QString rigAnnouncementFolder();

/// The ports to offer, each path once: the system's serial ports, then the announced virtual
/// rigs whose process is alive and whose device exists, the /tmp links to ptys, and last the
/// on-board UARTs (/dev/ttyS*), rarely a rig.
/// `announcements` and `linkFolder` are for tests.
[[nodiscard]] QList<RigPort>
availableRigPorts(const QString& announcements = rigAnnouncementFolder(),
                  const QString& linkFolder = QStringLiteral("/tmp"));

/// @brief While it lives, a file `<folder>/<pid>-<n>.rig` says "a virtual rig named `name`
/// serves on `path`"; removed when destroyed (a rig killed with -9 leaves one behind, which
/// availableRigPorts() ignores once the process is gone).
class RigAnnouncement {
public:
    RigAnnouncement(const QString& path, const QString& name,
                    const QString& folder = rigAnnouncementFolder());
    ~RigAnnouncement();
    RigAnnouncement(const RigAnnouncement&) = delete;
    RigAnnouncement& operator=(const RigAnnouncement&) = delete;

    /// The announcement file, empty when it could not be written (nothing is listed then).
    [[nodiscard]] const QString& file() const { return file_; }

private:
    QString file_;
};

} // namespace kw::serial
