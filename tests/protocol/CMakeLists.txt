# core/protocol: framing, messages, parameter table, versions, fault injection.
rwp_add_gtest(test_protocol
    SOURCES
        test_crc_cobs.cpp
        test_frame.cpp
        test_messages.cpp
        test_params.cpp
        test_version.cpp
        test_fault_injection.cpp
        test_docs.cpp
        doc_gen.cpp
    LIBS rwp_core_protocol
    LABELS protocol)

# Prints the generated part of docs/protocol.md (tables, schema hash, example frames);
# `rwp_protocol_doc --update docs/protocol.md` rewrites it in place.
add_executable(rwp_protocol_doc doc_tool.cpp doc_gen.cpp)
target_link_libraries(rwp_protocol_doc PRIVATE rwp_core_protocol)
rwp_set_warnings(rwp_protocol_doc)
