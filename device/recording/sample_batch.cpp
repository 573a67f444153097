#include "device/recording/sample_batch.hpp"

namespace rwp::recording {

void registerMetaTypes() {
    static const bool once = [] {
        qRegisterMetaType<Sample>("rwp::recording::Sample");
        qRegisterMetaType<SampleBatch>("rwp::recording::SampleBatch");
        return true;
    }();
    (void)once;
}

} // namespace rwp::recording
