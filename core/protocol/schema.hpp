#pragma once
/// The message schema as data: one descriptor per message (an ordered list of fields, each a
/// wire name and a member pointer, or a reserved field), from which everything else follows:
///  - the canonical layout string of the message table ("u16 token;u8 mode;u8 reserved"),
///    built here at compile time, hence the length limits, the schema hash and the generated
///    tables of docs/protocol.md;
///  - encodePayload()/decodePayload() (messages.cpp), generic loops over the same descriptor.
/// A field's wire type is the type of its member (u8/u16/u32/u64/f32, an 8-bit enum as u8,
/// std::array<char, N> as cN). Swapping two fields, or changing a member's type, changes the
/// layout string and so the schema hash. constexpr only; no heap, nothing at run time.

#include <array>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <type_traits>

namespace rwp::protocol::schema {

/// Wire spelling of a member type: kind letter and number ("u16", "f32", "c16").
template <typename T, typename = void> struct WireType;
template <> struct WireType<std::uint8_t> {
    static constexpr char kKind = 'u';
    static constexpr std::size_t kNumber = 8;
    static constexpr std::size_t kSize = 1;
};
template <> struct WireType<std::uint16_t> {
    static constexpr char kKind = 'u';
    static constexpr std::size_t kNumber = 16;
    static constexpr std::size_t kSize = 2;
};
template <> struct WireType<std::uint32_t> {
    static constexpr char kKind = 'u';
    static constexpr std::size_t kNumber = 32;
    static constexpr std::size_t kSize = 4;
};
template <> struct WireType<std::uint64_t> {
    static constexpr char kKind = 'u';
    static constexpr std::size_t kNumber = 64;
    static constexpr std::size_t kSize = 8;
};
template <> struct WireType<float> {
    static constexpr char kKind = 'f';
    static constexpr std::size_t kNumber = 32;
    static constexpr std::size_t kSize = 4;
};
template <> struct WireType<char> {
    static constexpr char kKind = 'c';
    static constexpr std::size_t kNumber = 1;
    static constexpr std::size_t kSize = 1;
};
template <std::size_t N> struct WireType<std::array<char, N>> {
    static constexpr char kKind = 'c';
    static constexpr std::size_t kNumber = N;
    static constexpr std::size_t kSize = N;
};
/// Enums travel as their (8-bit) underlying type.
template <typename E> struct WireType<E, std::enable_if_t<std::is_enum_v<E>>>
    : WireType<std::underlying_type_t<E>> {
    static_assert(sizeof(E) == 1, "wire enums are u8");
};

/// A field: wire name and the member that holds it.
template <typename M, typename T> struct Field {
    using Message = M;
    using Type = T;
    const char* name;
    T M::*member;
};
/// A reserved field: sent as 0, ignored on receipt, no member.
template <typename T> struct Reserved {
    using Type = T;
    const char* name;
};

template <typename M, typename T> constexpr Field<M, T> field(const char* name, T M::*member) {
    return Field<M, T>{name, member};
}
template <typename T> constexpr Reserved<T> reserved() { return Reserved<T>{"reserved"}; }

/// Descriptor of a message (specialized in messages.hpp): `kFields`, a tuple of Field /
/// Reserved in wire order; for a message with a repeated element also `Element` (the element
/// type) and `kElement` (its fields).
template <typename M> struct Schema;

// --- layout strings at compile time ---------------------------------------------------------

constexpr std::size_t stringLength(const char* s) {
    std::size_t n = 0;
    while (s[n] != '\0') {
        ++n;
    }
    return n;
}
constexpr std::size_t decimalDigits(std::size_t v) {
    std::size_t n = 1;
    while (v >= 10) {
        v /= 10;
        ++n;
    }
    return n;
}
template <typename F> constexpr std::size_t spelledLength(const F& f) {
    return 1 + decimalDigits(WireType<typename F::Type>::kNumber) + 1 + stringLength(f.name);
}
template <typename Tuple> constexpr std::size_t layoutLength(const Tuple& fields) {
    std::size_t n = 0;
    std::size_t count = 0;
    std::apply([&](const auto&... f) { ((n += spelledLength(f), ++count), ...); }, fields);
    return count == 0 ? 0 : n + count - 1; // ';' between fields
}
template <typename Tuple> constexpr std::size_t wireSize(const Tuple& fields) {
    std::size_t n = 0;
    std::apply([&](const auto&... f) {
        ((n += WireType<typename std::decay_t<decltype(f)>::Type>::kSize), ...);
    }, fields);
    return n;
}

template <std::size_t N> struct FixedString {
    char data[N] = {};
};

template <std::size_t N, typename Tuple> constexpr FixedString<N> buildLayout(const Tuple& fields) {
    FixedString<N> out{};
    std::size_t pos = 0;
    bool first = true;
    auto append = [&](const auto& f) {
        using W = WireType<typename std::decay_t<decltype(f)>::Type>;
        if (!first) {
            out.data[pos++] = ';';
        }
        first = false;
        out.data[pos++] = W::kKind;
        const std::size_t digits = decimalDigits(W::kNumber);
        std::size_t v = W::kNumber;
        for (std::size_t i = 0; i < digits; ++i) {
            out.data[pos + digits - 1 - i] = static_cast<char>('0' + v % 10);
            v /= 10;
        }
        pos += digits;
        out.data[pos++] = ' ';
        for (std::size_t i = 0; f.name[i] != '\0'; ++i) {
            out.data[pos++] = f.name[i];
        }
    };
    std::apply([&](const auto&... f) { (append(f), ...); }, fields);
    out.data[pos] = '\0';
    return out;
}

/// Layout string of a message's fixed part, e.g. Layout<ModeSetMsg>::kText.data.
template <typename M> struct Layout {
    static constexpr std::size_t kLength = layoutLength(Schema<M>::kFields);
    static constexpr FixedString<kLength + 1> kText = buildLayout<kLength + 1>(Schema<M>::kFields);
    static constexpr std::size_t kSize = wireSize(Schema<M>::kFields);
};
/// Layout string of a message's repeated element.
template <typename M> struct ElementLayout {
    static constexpr std::size_t kLength = layoutLength(Schema<M>::kElement);
    static constexpr FixedString<kLength + 1> kText =
        buildLayout<kLength + 1>(Schema<M>::kElement);
    static constexpr std::size_t kSize = wireSize(Schema<M>::kElement);
};

} // namespace rwp::protocol::schema
