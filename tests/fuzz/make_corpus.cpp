// Writes the seed corpus of the fuzz targets (tests/fuzz/corpus/<target>/): one valid frame or
// payload per message plus the awkward cases (garbage, lost delimiter, long zero-free runs).
// Built and run by `tests/fuzz/run.sh --make-corpus`; the output is committed.
#include "../protocol/sample_messages.hpp"

#include <cstdio>
#include <string>
#include <vector>

using namespace rwp::protocol;
using namespace rwp::protocol::test;

namespace {
void write(const std::string& dir, const std::string& name, const std::vector<std::uint8_t>& b) {
    const std::string path = dir + "/" + name;
    FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) {
        std::perror(path.c_str());
        std::exit(1);
    }
    if (!b.empty()) {
        std::fwrite(b.data(), 1, b.size(), f);
    }
    std::fclose(f);
}
} // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_corpus <tests/fuzz/corpus>\n");
        return 2;
    }
    const std::string root = argv[1];
    Rng rng(2020);
    std::vector<std::uint8_t> stream;
    for (std::size_t i = 0; i < kMessageTable.size(); ++i) {
        const MessageInfo& info = kMessageTable[i];
        SentFrame f;
        do {
            f = randomFrame(rng, static_cast<std::uint16_t>(i));
        } while (f.id != info.id);
        write(root + "/frame_decoder", std::string("frame_") + info.name, f.wire);
        std::vector<std::uint8_t> m{static_cast<std::uint8_t>(i)};
        m.insert(m.end(), f.payload.begin(), f.payload.end());
        write(root + "/messages", std::string("payload_") + info.name, m);
        stream.insert(stream.end(), f.wire.begin(), f.wire.end());
    }
    write(root + "/frame_decoder", "stream_all", stream);

    std::vector<std::uint8_t> garbage;
    for (int i = 0; i < 300; ++i) {
        garbage.push_back(static_cast<std::uint8_t>(1 + rng() % 255));
    }
    const SentFrame t = makeFrame(randomTelemetry(rng), 7);
    std::vector<std::uint8_t> g = garbage;
    g.push_back(0);
    g.insert(g.end(), t.wire.begin(), t.wire.end());
    write(root + "/frame_decoder", "garbage_then_frame", g);

    std::vector<std::uint8_t> merged = t.wire;
    merged.pop_back(); // lost delimiter
    merged.insert(merged.end(), t.wire.begin(), t.wire.end());
    write(root + "/frame_decoder", "lost_delimiter", merged);

    ParamBatchMsg batch;
    batch.count = kMaxBatchEntries;
    for (std::size_t i = 0; i < batch.count; ++i) {
        batch.entries[i] = {static_cast<std::uint16_t>(0x0101 + i), 1.5f}; // few zero bytes
    }
    write(root + "/frame_decoder", "largest_batch", makeFrame(batch, 0x0101).wire);

    auto payloadSeed = [&](const char* name, auto msg) {
        const SentFrame f = makeFrame(msg, 1);
        std::size_t index = 0;
        while (kMessageTable[index].id != f.id) {
            ++index;
        }
        std::vector<std::uint8_t> m{static_cast<std::uint8_t>(index)};
        m.insert(m.end(), f.payload.begin(), f.payload.end());
        write(root + "/messages", name, m);
        write(root + "/frame_decoder", std::string("frame_") + name, f.wire);
    };
    ReferenceProgramMsg train;
    train.pulseCount = 4;
    train.pulses[0] = {2.0f, 0.2f, 0.14f};
    train.pulses[1] = {4.0f, 0.2f, -0.14f};
    train.pulses[2] = {6.0f, 0.2f, 0.14f};
    train.pulses[3] = {8.0f, 0.2f, -0.14f};
    payloadSeed("valid_reference_train", train);
    ReferenceProgramMsg periodic;
    periodic.flags = reference_flag::kPeriodic | reference_flag::kAlternate;
    periodic.periodicStart = 2.0f;
    periodic.periodicPeriod = 2.0f;
    periodic.periodicWidth = 0.2f;
    periodic.periodicAmplitude = 0.14f;
    payloadSeed("valid_reference_periodic", periodic);
    payloadSeed("valid_param_set_gamma", ParamSetMsg{30, 1, 1.0f});
    IdentityMsg id;
    id.setName("rwp-fw-sil");
    id.protocolVersion = kProtocolVersion;
    id.schemaHash = kSchemaHash;
    id.paramCount = static_cast<std::uint16_t>(kParamCount);
    payloadSeed("valid_identity", id);

    write(root + "/cobs", "empty", {});
    write(root + "/cobs", "zeros", std::vector<std::uint8_t>(300, 0));
    std::vector<std::uint8_t> run254(254);
    for (std::size_t i = 0; i < run254.size(); ++i) {
        run254[i] = static_cast<std::uint8_t>(i + 1);
    }
    write(root + "/cobs", "run254", run254);
    run254.push_back(0xFF);
    write(root + "/cobs", "run255", run254);
    write(root + "/cobs", "encoded_frame", t.wire);
    std::printf("corpus written to %s\n", root.c_str());
    return 0;
}
