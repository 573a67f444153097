#include "firmware/qemu/qemu_hal.hpp"

#include "firmware/qemu/cortex_m.hpp"

namespace rwp::fw::qemu {
namespace {
constexpr std::uint32_t kTicksPerUs = cm::kCoreClockHz / 1000000U; // 25
volatile std::uint32_t& icsr() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000ED04U); }
constexpr std::uint32_t kIcsrPendStSet = 1U << 26;
} // namespace

void QemuHal::startTimer(std::uint32_t periodUs) {
    const std::uint32_t primask = cm::disableIrq();
    // The new period starts now: carry the time already elapsed in the current one into the
    // base, or micros() would step back (by up to one old period) at every period change, and
    // every "now - then" of the application (watchdog, link timeout) would wrap.
    const std::uint32_t now = micros();
    auto& st = cm::sysTick();
    const std::uint32_t load = periodUs * kTicksPerUs - 1U;
    st.ctrl = 0;
    st.load = load > 0xFFFFFFU ? 0xFFFFFFU : load;
    st.value = 0; // restart the period now
    m_baseUs = now;
    m_periodUs = periodUs;
    st.ctrl = 0x7; // core clock, interrupt, enable
    cm::restoreIrq(primask);
}

std::uint32_t QemuHal::micros() const {
    const std::uint32_t primask = cm::disableIrq();
    auto& st = cm::sysTick();
    std::uint32_t base = m_baseUs;
    std::uint32_t val = st.value;
    if ((icsr() & kIcsrPendStSet) != 0U) {
        // The counter wrapped but the handler has not run yet (we are masked): count it.
        val = st.value;
        base += m_periodUs;
    }
    const std::uint32_t load = st.load;
    cm::restoreIrq(primask);
    return base + (load - val) / kTicksPerUs;
}

EncoderSample QemuHal::readEncoders() {
    if (m_stallForUs != 0U && static_cast<std::int32_t>(micros() - m_stallAtUs) >= 0) {
        // Count SysTick down-counts directly: inside the handler micros() cannot see more than
        // one pending period.
        auto& st = cm::sysTick();
        const std::uint32_t period = st.load + 1U;
        const std::uint32_t target = m_stallForUs * kTicksPerUs;
        std::uint32_t elapsed = 0;
        std::uint32_t prev = st.value;
        while (elapsed < target) {
            const std::uint32_t cur = st.value;
            elapsed += prev >= cur ? prev - cur : prev + period - cur;
            prev = cur;
        }
        m_stallForUs = 0;
    }
    return m_rig.sample();
}

bool QemuHal::storageRead(std::size_t offset, void* dst, std::size_t n) {
    if (offset > kStorageSize || n > kStorageSize - offset) {
        return false;
    }
    auto* d = static_cast<std::uint8_t*>(dst);
    for (std::size_t i = 0; i < n; ++i) {
        d[i] = m_storageErased ? m_storage[offset + i] : std::uint8_t{0xFF};
    }
    return true;
}

bool QemuHal::storageWrite(std::size_t offset, const void* src, std::size_t n) {
    if (offset > kStorageSize || n > kStorageSize - offset) {
        return false;
    }
    if (!m_storageErased) { // first write: the store starts erased
        for (std::uint8_t& b : m_storage) {
            b = 0xFF;
        }
        m_storageErased = true;
    }
    const auto* s = static_cast<const std::uint8_t*>(src);
    for (std::size_t i = 0; i < n; ++i) {
        m_storage[offset + i] = s[i];
    }
    return true;
}

std::uint32_t QemuHal::sinceKickUs() const {
    const std::uint32_t primask = cm::disableIrq();
    const std::uint32_t d = micros() - m_lastKickUs;
    cm::restoreIrq(primask);
    return d;
}

std::uint32_t QemuHal::enterCritical() { return cm::disableIrq(); }

void QemuHal::exitCritical(std::uint32_t state) { cm::restoreIrq(state); }

} // namespace rwp::fw::qemu
