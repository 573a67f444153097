# core/json: the JSON reader (grammar, escapes, numbers, positions in errors, duplicate keys).
rwp_add_gtest(test_json
    SOURCES test_json.cpp
    LIBS rwp_core_json
    LABELS json)
