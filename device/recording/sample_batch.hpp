#pragma once
/// Samples as they travel between threads and objects: a SampleBatch is what a link hands out
/// per signal and what the recorder takes in. Qt Core (QVector is implicitly shared, so a batch
/// is cheap to pass through a queued connection).

#include "device/recording/sample.hpp"

#include <QMetaType>
#include <QVector>

namespace rwp::recording {

/// A batch of consecutive samples (oldest first). Implicitly shared: cheap to pass by signal.
using SampleBatch = QVector<Sample>;

/// Registers Sample and SampleBatch for queued connections (idempotent; the Recorder and every
/// Link call it).
void registerMetaTypes();

} // namespace rwp::recording

Q_DECLARE_METATYPE(rwp::recording::Sample)
Q_DECLARE_METATYPE(rwp::recording::SampleBatch)
