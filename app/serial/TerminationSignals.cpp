#include "serial/TerminationSignals.h"

#include <QSocketNotifier>

#include <csignal>
#include <stdexcept>
#include <sys/socket.h>
#include <unistd.h>

namespace kw::serial {

namespace {
int gPipe[2] = {-1, -1};
// A closed terminal (SIGHUP) ends a recording as Ctrl-C does: rig safe, run finished.
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void onTerminationSignal(int number) {
    const unsigned char byte = static_cast<unsigned char>(number);
    // Only async-signal-safe calls here; the Qt side does the rest.
    [[maybe_unused]] const ssize_t n = ::write(gPipe[0], &byte, 1);
}
} // namespace

TerminationSignals::TerminationSignals(QObject* parent) : QObject(parent) {
    if (gPipe[0] >= 0)
        throw std::logic_error("TerminationSignals: only one at a time");
    if (::socketpair(AF_UNIX, SOCK_STREAM, 0, gPipe) != 0)
        throw std::runtime_error("TerminationSignals: socketpair failed");
    notifier_ = new QSocketNotifier(gPipe[1], QSocketNotifier::Read, this);
    connect(notifier_, &QSocketNotifier::activated, this, [this] {
        unsigned char byte = 0;
        if (::read(gPipe[1], &byte, 1) == 1)
            emit requested(byte);
    });
    struct sigaction action {};
    action.sa_handler = onTerminationSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    for (const int number : kSignals)
        ::sigaction(number, &action, nullptr);
}

QString TerminationSignals::describe(int number) {
    switch (number) {
    case SIGINT: return QStringLiteral("interrupted (SIGINT)");
    case SIGTERM: return QStringLiteral("terminated (SIGTERM)");
    case SIGHUP: return QStringLiteral("hung up (SIGHUP: the terminal closed)");
    default: return QStringLiteral("signal %1").arg(number);
    }
}

TerminationSignals::~TerminationSignals() {
    for (const int number : kSignals)
        std::signal(number, SIG_DFL);
    delete notifier_;
    ::close(gPipe[0]);
    ::close(gPipe[1]);
    gPipe[0] = gPipe[1] = -1;
}

} // namespace kw::serial
