// googletest main with a QCoreApplication (links, timers and QSerialPort need an event loop).
#include "device/link.hpp"

#include <QCoreApplication>

#include <gtest/gtest.h>

// Qt is not built with ThreadSanitizer: the posting (worker thread) and deleting (receiver thread)
// of QEvents happen inside libQt6Core under Qt's own, uninstrumented locking. Only that Qt-internal
// pair is suppressed; the device code hands its data over through std::mutex (task_queue.hpp),
// which ThreadSanitizer checks.
extern "C" const char* __tsan_default_suppressions();
extern "C" const char* __tsan_default_suppressions() {
    return "race:QCoreApplicationPrivate::sendPostedEvents\n";
}

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    rwp::device::registerMetaTypes();
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
