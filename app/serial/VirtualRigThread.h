#pragma once
/// @file VirtualRigThread.h
/// @brief A virtual rig served in this process: a VirtualRigServer on a pseudo-terminal, on a
/// thread of its own (its clock must not wait for the GUI), announced like `koopman-cli rig`.
/// What the Serial panel's "virtual rig" port entries start, so the workbench can be tried
/// without hardware and without a second program.
#include "serial/RigPorts.h"
#include "serial/VirtualRigServer.h"

#include <QString>
#include <QThread>

#include <memory>

namespace kw::serial {

/// @brief Serves from construction to destruction; the destructor stops the server on its
/// thread (the pty closes: a connected recorder sees a pulled cable) and joins the thread.
class VirtualRigThread {
public:
    /// Throws what VirtualRigServer throws (unknown rig, no pty).
    explicit VirtualRigThread(const VirtualRigOptions& options);
    ~VirtualRigThread();
    VirtualRigThread(const VirtualRigThread&) = delete;
    VirtualRigThread& operator=(const VirtualRigThread&) = delete;

    /// The pty's slave path, what a recorder opens.
    [[nodiscard]] QString devicePath() const { return path_; }
    /// The rig's announced name (soft2d-virtual).
    [[nodiscard]] QString name() const { return name_; }

private:
    QThread thread_;
    std::unique_ptr<VirtualRigServer> server_; ///< lives on thread_
    QString path_;
    QString name_;
    std::unique_ptr<RigAnnouncement> announcement_;
};

} // namespace kw::serial
