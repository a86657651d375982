#include "serial/VirtualRigThread.h"

namespace kw::serial {

VirtualRigThread::VirtualRigThread(const VirtualRigOptions& options)
    : server_(std::make_unique<VirtualRigServer>(options)) {
    path_ = server_->devicePath();
    name_ = QString::fromStdString(server_->endpoint().identity().name);
    thread_.setObjectName(QStringLiteral("virtual-rig"));
    server_->moveToThread(&thread_);
    thread_.start();
    QMetaObject::invokeMethod(server_.get(), &VirtualRigServer::start,
                              Qt::BlockingQueuedConnection);
    announcement_ = std::make_unique<RigAnnouncement>(path_, name_);
}

VirtualRigThread::~VirtualRigThread() {
    announcement_.reset();
    // Destroyed on its own thread, where its timers and socket notifier live.
    QMetaObject::invokeMethod(
        server_.get(), [this] { server_.reset(); }, Qt::BlockingQueuedConnection);
    thread_.quit();
    thread_.wait();
}

} // namespace kw::serial
