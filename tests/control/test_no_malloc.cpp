// The control step never allocates: Eigen's EIGEN_RUNTIME_NO_MALLOC check plus a counting global
// operator new around every step function, in float and double, for every mode.
// GCC pairs the replaced operator new (malloc) with the replaced sized delete (free) across
// inlined gtest code and warns of a mismatch that is not one: both sides are replaced here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<int> gEigenAssertFailures{0};
std::atomic<bool> gCounting{false};
std::atomic<long> gNewCalls{0};
} // namespace

// Release builds define NDEBUG, which would compile eigen_assert (and thus the no-malloc check)
// out: route it to a counter so the check is active in every build type.
#define eigen_assert(x)                                                                          \
    do {                                                                                         \
        if (!(x)) {                                                                              \
            gEigenAssertFailures.fetch_add(1);                                                   \
        }                                                                                        \
    } while (false)
#define EIGEN_RUNTIME_NO_MALLOC
#include <Eigen/Core>

#include "core/runtime/control_step.hpp"
#include "core/control/control.hpp"
#include "core/control/kalman_defaults.hpp"

#include <gtest/gtest.h>

void* operator new(std::size_t n) {
    if (gCounting.load()) {
        gNewCalls.fetch_add(1);
    }
    if (void* p = std::malloc(n == 0 ? 1 : n)) {
        return p;
    }
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

struct NoMallocScope {
    NoMallocScope() {
        gEigenAssertFailures.store(0);
        gNewCalls.store(0);
        Eigen::internal::set_is_malloc_allowed(false);
        gCounting.store(true);
    }
    ~NoMallocScope() {
        gCounting.store(false);
        Eigen::internal::set_is_malloc_allowed(true);
    }
};

template <typename S> void runAllSteps() {
    using rwp::control::Mode;
    // the paper's first pulse: +0.14 rad on [2, 2.2) s
    const auto pulse = [](S t) { return t >= S(2) && t < static_cast<S>(2.2) ? static_cast<S>(0.14) : S(0); };
    for (const Mode m : {Mode::LqrOnly, Mode::LqrContinuousCbf, Mode::LqrDiscreteCbf}) {
        const rwp::control::SafetyController<S> ctrl(rwp::control::paperConfig<S>(m));
        // the robust barrier with the Kalman filter (its margin terms are prepared by
        // configure(), also checked inside the scope: the firmware calls it at a tick boundary)
        rwp::control::FilterConfig<S> rcfg = rwp::control::paperConfig<S>(m);
        rcfg.robust = true;
        const double period = m == Mode::LqrDiscreteCbf ? 0.02 : 0.001;
        rwp::control::kalman_defaults::setDefaultErrorModel(rcfg, period);
        rwp::control::KalmanEstimator<S> kf(rwp::control::kalman_defaults::defaultGains<S>(period));
        rwp::control::SafetyController<S> robust;
        S sum = S(0);
        {
            NoMallocScope guard;
            robust.configure(rcfg);
            for (int k = 0; k < 2000; ++k) {
                const S t = static_cast<S>(k) * static_cast<S>(0.005);
                const S alpha = static_cast<S>(0.09) * std::sin(t);
                const rwp::control::Vec3<S> x(alpha, static_cast<S>(0.09) * std::cos(t), S(3));
                const auto r = ctrl.step(x, pulse(t));
                sum += r.u;
                const rwp::control::Vec3<S> xk = kf.update(alpha, static_cast<S>(3) * t);
                const auto rr = robust.step(xk, pulse(t));
                kf.setAppliedInput(rr.u);
                sum += rr.u;
            }
            const auto nan = std::numeric_limits<S>::quiet_NaN();
            sum += ctrl.step(rwp::control::Vec3<S>(nan, S(0), S(0)), S(0)).u;
            sum += robust.step(kf.update(nan, S(0)), S(0)).u;
            kf.reset();
        }
        EXPECT_EQ(gEigenAssertFailures.load(), 0) << toString(m);
        EXPECT_EQ(gNewCalls.load(), 0) << toString(m);
        EXPECT_TRUE(std::isfinite(sum));
    }
}

} // namespace

TEST(NoMalloc, StepDoesNotAllocateDouble) { runAllSteps<double>(); }

// The firmware's whole per-tick step (core/runtime/control_step.hpp) in every mode, with the
// reference schedule and both estimators, on encoder counts and on angles.
TEST(NoMalloc, TheFirmwaresControlStepDoesNotAllocate) {
    for (const float mode : {0.0f, 1.0f, 2.0f}) {
        for (const float estimator : {0.0f, 1.0f}) {
            rwp::protocol::ParamSet p;
            ASSERT_EQ(p.set(rwp::protocol::ParamId::Mode, mode), rwp::protocol::ParamStatus::Ok);
            ASSERT_EQ(p.set(rwp::protocol::ParamId::Estimator, estimator), rwp::protocol::ParamStatus::Ok);
            rwp::runtime::ConfigBuilder builder;
            rwp::runtime::RuntimeConfig cfg;
            ASSERT_EQ(builder.build(p, cfg), rwp::protocol::ParamStatus::Ok);
            rwp::protocol::ReferenceProgramMsg prog;
            prog.pulseCount = 1;
            prog.pulses[0].start = 0.2f;
            prog.pulses[0].width = 0.2f;
            prog.pulses[0].amplitude = 0.14f;
            rwp::protocol::ReferenceSchedule schedule;
            ASSERT_EQ(schedule.load(prog), rwp::protocol::CommandResult::Ok);
            rwp::runtime::ControlStep step(2048.0f, 237.6f);
            step.setKalmanGains(cfg.kalman);
            float sum = 0.0f;
            {
                NoMallocScope guard;
                step.startReference(schedule);
                for (int k = 0; k < 1000; ++k) {
                    step.advanceReference(cfg.periodUs);
                    rwp::runtime::StepRecord rec;
                    rwp::runtime::EncoderCounts enc;
                    enc.pendulum = static_cast<std::int32_t>(30.0 * std::sin(0.01 * k));
                    enc.wheel = 7 * k;
                    enc.valid = k != 500; // one unreadable sample
                    if (k % 2 == 0) {
                        (void)step.sense(enc, cfg.periodUs, cfg, rec);
                    } else {
                        (void)step.senseAngles(0.001f * static_cast<float>(enc.pendulum), 0.02f * static_cast<float>(k),
                                               cfg.periodUs, cfg, rec);
                    }
                    if (k == 10) {
                        step.arm();
                    }
                    const float u = step.control(cfg, rwp::runtime::ControlStep::cbfScheduled(cfg, true, 1000000), rec);
                    step.applied(std::isfinite(u) ? u : 0.0f);
                    sum += std::isfinite(u) ? u : 0.0f;
                }
            }
            EXPECT_EQ(gEigenAssertFailures.load(), 0) << "mode " << mode << " estimator " << estimator;
            EXPECT_EQ(gNewCalls.load(), 0) << "mode " << mode << " estimator " << estimator;
            EXPECT_TRUE(std::isfinite(sum));
        }
    }
}
TEST(NoMalloc, StepDoesNotAllocateFloat) { runAllSteps<float>(); }

TEST(NoMalloc, TheCheckItselfWorks) {
    // Positive control: a dynamic Eigen matrix inside the scope must be caught by both checks.
    {
        NoMallocScope guard;
        Eigen::MatrixXd m(8, 8);
        m.setZero();
        EXPECT_EQ(m.sum(), 0.0);
        // through a volatile function pointer so the allocation cannot be elided
        void* (*volatile allocate)(std::size_t) = &::operator new;
        void* p = allocate(64);
        ::operator delete(p);
        EXPECT_GT(gEigenAssertFailures.load(), 0);
        EXPECT_GT(gNewCalls.load(), 0);
    }
}
