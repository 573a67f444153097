#pragma once
/// Recording a link: the glue between a Link and a recording::Recorder. The recorder knows
/// nothing of links (it takes samples, parameter changes and link states through its
/// thread-safe calls); these two functions say what a Link contributes.

#include "device/links/link.hpp"
#include "device/recording/recorder.hpp"

namespace rwp::links {

/// Everything a Link knows for a recording's '#' lines: firmware identity, the parameters in
/// force (and which were read back), the mode, the link's kind and description.
[[nodiscard]] recording::RecordingMetadata recordingMetadata(const Link& link);

/// Feed the recorder from the link until recorder.detach() (or the next follow): samplesReady,
/// paramValueChanged (with a source time), stateChanged (lost / restored) and boardReplaced.
/// The link must live in the recorder's thread.
void followLink(recording::Recorder& recorder, Link& link);

} // namespace rwp::links
