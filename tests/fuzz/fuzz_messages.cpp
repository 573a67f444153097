// libFuzzer target: the message decoders on arbitrary payloads. Byte 0 selects the message
// (index into the message table), the rest is the payload.
#include "fuzz_common.hpp"

using namespace rwp::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) {
        return 0;
    }
    const MessageInfo& info = kMessageTable[data[0] % kMessageTable.size()];
    rwp::protocol::fuzz::decodeAs(info.id, data + 1, size - 1);
    return 0;
}
