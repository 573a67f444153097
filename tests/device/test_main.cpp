// googletest main with a QCoreApplication (links, timers and QSerialPort need an event loop).
#include "device/links/link.hpp"

#include <QCoreApplication>

#include <gtest/gtest.h>

// Qt is not built with ThreadSanitizer, so its own (futex-based, uninstrumented) locking is
// invisible to it. Two Qt-internal pairs are suppressed: the posting (worker thread) and deleting
// (receiver thread) of QEvents, and the wake-up of a finished QThread's internal wait condition
// (QThread::wait() orders it before the destruction). The device code hands its data over
// through std::mutex (task_queue.hpp), which ThreadSanitizer checks.
extern "C" const char* __tsan_default_suppressions();
extern "C" const char* __tsan_default_suppressions() {
    return "race:QCoreApplicationPrivate::sendPostedEvents\n"
           "race:QWaitCondition::~QWaitCondition\n";
}

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    rwp::links::registerMetaTypes();
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
