// The Link conformance suite (link_conformance.hpp) over the simulated board and rwp-fw-sil.
#include "link_conformance.hpp"

namespace rwp::device::test {
using ConformanceTargets = ::testing::Types<SimulatedTarget, SilTarget>;
INSTANTIATE_TYPED_TEST_SUITE_P(Conformance, LinkConformance, ConformanceTargets, TargetName);
} // namespace rwp::device::test
