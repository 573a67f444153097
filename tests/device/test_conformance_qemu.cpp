// The Link conformance suite (link_conformance.hpp) over rwp-fw-qemu (label qemu).
#include "link_conformance.hpp"

namespace rwp::test {
using QemuTargets = ::testing::Types<QemuTarget>;
INSTANTIATE_TYPED_TEST_SUITE_P(Conformance, LinkConformance, QemuTargets, TargetName);
} // namespace rwp::test
