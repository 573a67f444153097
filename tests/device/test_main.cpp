// googletest main with a QCoreApplication (links, timers and QSerialPort need an event loop).
#include "device/link.hpp"

#include <QCoreApplication>

#include <gtest/gtest.h>

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    rwp::device::registerMetaTypes();
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
