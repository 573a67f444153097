// ProtocolSession (protocol_session.hpp), the requests: the one-slot queue the firmware's
// mailbox allows, parameter writes and their readbacks, commands, retries and timeouts. The
// connection and telemetry are in protocol_session.cpp.
#include "device/links/protocol_session.hpp"

#include "device/links/texts.hpp"

#include <algorithm>
#include <cstring>

namespace rwp::links {

using protocol::MsgId;

void ProtocolSession::writeParams(std::uint32_t requestId, const ParamGroupWrite& group) {
    Request r;
    r.kind = Request::Kind::Params;
    r.requestId = requestId;
    r.group = group;
    r.paramResult.requestId = requestId;
    if (group.isEmpty() || group.size() > protocol::kMaxBatchEntries) {
        r.paramResult.message = QStringLiteral("a group has 1..%1 parameters, not %2")
                                    .arg(protocol::kMaxBatchEntries)
                                    .arg(group.size());
        emit paramWriteDone(requestId, r.paramResult);
        return;
    }
    enqueue(std::move(r), false);
}

void ProtocolSession::command(std::uint32_t requestId, Command c, std::uint32_t arg,
             const ReferenceProgram& program) {
    Request r;
    r.kind = Request::Kind::Command;
    r.requestId = requestId;
    r.command = c;
    r.arg = arg;
    r.program = program;
    enqueue(std::move(r), c == Command::Disarm);
}

void ProtocolSession::refresh() {
    if (m_state != LinkState::Connected) {
        return;
    }
    for (const protocol::ParamInfo& p : protocol::kParamTable) {
        protocol::ParamGetMsg m;
        m.id = static_cast<std::uint16_t>(p.id);
        m.token = 0;
        send(m);
    }
}
void ProtocolSession::flushBatch() {
    if (!m_batch.isEmpty()) {
        // hand the buffer over instead of sharing it: the worker never writes into memory
        // the GUI thread may still be reading (Qt's detach check is a relaxed load)
        recording::SampleBatch out;
        out.swap(m_batch);
        m_batch.reserve(64);
        emit samples(out);
    }
}

void ProtocolSession::scheduleRefresh(double t_s) {
    Request r;
    r.kind = Request::Kind::Refresh;
    r.atS = t_s;
    for (const protocol::ParamInfo& p : protocol::kParamTable) {
        r.readbackPending[static_cast<std::uint16_t>(p.id)] = true;
    }
    enqueue(std::move(r), false);
}

void ProtocolSession::onParamValue(const protocol::ParamValueMsg& m) {
    const protocol::ParamInfo* info = protocol::findParam(m.id);
    if (m_current && m_current->kind == Request::Kind::Refresh && m.token == m_current->token) {
        auto it = m_current->readbackPending.find(m.id);
        if (it != m_current->readbackPending.end() && it->second) {
            it->second = false;
            if (info != nullptr) {
                emit paramValue(m.id, m.value, m.paramEpoch, m_current->atS);
            }
        }
        const bool done = std::none_of(m_current->readbackPending.begin(),
                                       m_current->readbackPending.end(),
                                       [](const auto& kv) { return kv.second; });
        if (done) {
            m_current.reset();
            pump();
        }
        return;
    }
    const bool ownReadback = m_current && m_current->kind == Request::Kind::Params &&
                             m_current->phase == Request::Phase::Readback &&
                             m.token == m_current->token && m_current->batchOk;
    const bool ours = m.token == 0 || (m_current && m.token == m_current->token);
    if (info != nullptr && !ownReadback && ours) {
        // value in force (also when a write was refused: the old value stays); the readback
        // of an applied group is published by finishParams() with the time it took effect.
        // An answer to another client (a token we did not send) is not taken: its change
        // comes with the param_epoch it bumps, read back with the time it took effect.
        emit paramValue(m.id, m.value, m.paramEpoch, -1.0);
    }
    if (m_current && m_current->kind == Request::Kind::Params &&
        m_current->phase == Request::Phase::Readback && m.token == m_current->token) {
        auto it = m_current->readbackPending.find(m.id);
        if (it != m_current->readbackPending.end() && it->second) {
            it->second = false;
            for (ParamResult& r : m_current->paramResult.results) {
                if (r.id == m.id) {
                    r.inForce = m.value;
                    r.haveInForce = true;
                    if (m.status != protocol::ParamStatus::Ok && r.status == protocol::ParamStatus::Ok) {
                        r.status = m.status;
                        r.error = paramStatusText(m.status, info);
                    }
                }
            }
            const bool done = std::none_of(m_current->readbackPending.begin(),
                                           m_current->readbackPending.end(),
                                           [](const auto& kv) { return kv.second; });
            if (done) {
                finishParams();
            }
        }
    }
    if (m_current && m_current->kind == Request::Kind::Command &&
        m_current->phase == Request::Phase::Readback && m.token == m_current->token) {
        auto it = m_current->readbackPending.find(m.id);
        if (it != m_current->readbackPending.end()) {
            it->second = false;
        }
        const bool done = std::none_of(m_current->readbackPending.begin(),
                                       m_current->readbackPending.end(),
                                       [](const auto& kv) { return kv.second; });
        if (done) {
            Request r = std::move(*m_current);
            m_current.reset();
            emit commandDone(r.requestId, r.outcome);
            pump();
        }
    }
}

void ProtocolSession::onBatchAck(const protocol::ParamBatchAckMsg& m) {
    if (!m_current || m_current->kind != Request::Kind::Params ||
        m_current->phase != Request::Phase::Send || m.token != m_current->token) {
        return;
    }
    Request& r = *m_current;
    if (m.status == protocol::ParamStatus::Busy && r.attempts <= m_o.requestRetries) {
        r.deadlineUs = nowUs() + 5000; // the mailbox is busy for a tick: resend shortly
        return;
    }
    r.batchOk = m.status == protocol::ParamStatus::Ok;
    ParamWriteResult& pr = r.paramResult;
    pr.results.clear();
    for (qsizetype i = 0; i < r.group.size(); ++i) {
        ParamResult x;
        x.id = r.group[i].id;
        x.requested = r.group[i].value;
        if (!r.batchOk) {
            const bool culprit = static_cast<std::size_t>(i) == m.failedIndex ||
                                 (m.failedIndex == 0xFF && x.id == m.failedId);
            x.status = culprit ? m.status : protocol::ParamStatus::BadBatch;
            x.error = paramStatusText(x.status, protocol::findParam(x.id));
        }
        pr.results.push_back(x);
    }
    if (r.batchOk && m_epochKnown && m.paramEpoch == static_cast<std::uint16_t>(m_epoch + 1U)) {
        m_epoch = m.paramEpoch; // our own change: its readback publishes it (finishParams)
    }
    if (r.batchOk) {
        pr.appliedAt_s = tickToTime(m.tick);
        pr.appliedTick = m.tick;
        pr.message = QStringLiteral("applied");
    } else {
        // the parameter, the value and the rule (the firmware names the parameter that decides,
        // also when it is a value in force outside the group)
        const protocol::ParamInfo* info = protocol::findParam(m.failedId);
        QString what = info != nullptr ? QString::fromLatin1(info->name)
                                       : m.failedId != 0 ? QStringLiteral("id %1").arg(m.failedId)
                                                         : QStringLiteral("the group");
        bool inGroup = false;
        for (const ParamWrite& w : r.group) {
            if (info != nullptr && w.id == m.failedId) {
                what += QStringLiteral(" = %1").arg(static_cast<double>(w.value));
                inGroup = true;
                break;
            }
        }
        if (info != nullptr && !inGroup) {
            what += QStringLiteral(" (the value in force)");
        }
        pr.message = QStringLiteral("%1: %2").arg(what, paramStatusText(m.status, info));
        if (!inGroup && info != nullptr) {
            // the refusal is about a value outside the group: every member carries the reason
            for (ParamResult& x : pr.results) {
                x.status = m.status;
                x.error = pr.message;
            }
        }
    }
    // read back every parameter of the group: the values in force decide
    r.phase = Request::Phase::Readback;
    r.attempts = 0;
    r.readbackPending.clear();
    for (const ParamWrite& w : r.group) {
        if (protocol::findParam(w.id) != nullptr) {
            r.readbackPending[w.id] = true;
        }
    }
    if (r.readbackPending.empty()) {
        finishParams();
        return;
    }
    sendCurrent();
}

void ProtocolSession::finishParams() {
    Request r = std::move(*m_current);
    m_current.reset();
    ParamWriteResult& pr = r.paramResult;
    pr.attempts = r.totalAttempts;
    pr.ok = r.batchOk;
    for (ParamResult& x : pr.results) {
        if (r.batchOk && x.haveInForce && std::memcmp(&x.inForce, &x.requested, sizeof(float)) != 0 &&
            x.status == protocol::ParamStatus::Ok) {
            x.error = QStringLiteral("readback %1 differs from the requested %2")
                          .arg(static_cast<double>(x.inForce))
                          .arg(static_cast<double>(x.requested));
            pr.ok = false;
        }
        if (r.batchOk && x.haveInForce) {
            emit paramValue(x.id, x.inForce, m_lastSample.paramEpoch, pr.appliedAt_s);
        }
    }
    emit paramWriteDone(r.requestId, pr);
    pump();
}

void ProtocolSession::onCommandAck(const protocol::CommandAckMsg& m) {
    if (!m_current || m_current->kind != Request::Kind::Command || m.token != m_current->token ||
        m_current->phase != Request::Phase::Send) {
        return; // (a repeated ACK during the readback of SAVE_PARAMS / RESTORE_DEFAULTS)
    }
    if (m.result == protocol::CommandResult::Busy &&
        m_current->attempts <= m_o.requestRetries) {
        m_current->deadlineUs = nowUs() + 5000;
        return;
    }
    Request r = std::move(*m_current);
    m_current.reset();
    CommandOutcome o;
    o.requestId = r.requestId;
    o.command = r.command;
    o.result = m.result;
    o.attempts = r.totalAttempts;
    o.faults = m.faultFlags;
    o.state = m.state;
    o.mode = m.mode;
    o.at_s = tickToTime(m.tick);
    o.tick = m.tick;
    o.message = commandResultText(m.result);
    if (r.command == Command::ClearFault && m.result == protocol::CommandResult::FaultActive &&
        m.faultFlags != 0U) {
        // the firmware names the conditions still present in the answer's fault flags
        o.message += QStringLiteral(": %1").arg(faultNames(m.faultFlags));
    }
    if (r.command == Command::SetMode && m.result == protocol::CommandResult::Ok) {
        emit paramValue(static_cast<std::uint16_t>(protocol::ParamId::Mode),
                        static_cast<float>(m.mode), m_lastSample.paramEpoch, o.at_s);
    }
    if ((r.command == Command::SaveParams || r.command == Command::RestoreDefaults) &&
        m.result == protocol::CommandResult::Ok) {
        r.outcome = o;
        m_current = std::move(r);
        startCommandReadback();
        return;
    }
    emit commandDone(r.requestId, o);
    pump();
}

void ProtocolSession::startCommandReadback() {
    Request& r = *m_current;
    r.phase = Request::Phase::Readback;
    r.attempts = 0;
    r.readbackPending.clear();
    for (const protocol::ParamInfo& p : protocol::kParamTable) {
        r.readbackPending[static_cast<std::uint16_t>(p.id)] = true;
    }
    sendCurrent();
}

void ProtocolSession::enqueue(Request&& r, bool front) {
    if (front && m_current && m_current->kind == Request::Kind::Refresh) {
        // a refresh never delays STOP: it starts again, whole, after the request in front
        Request again = std::move(*m_current);
        m_current.reset();
        for (auto& kv : again.readbackPending) {
            kv.second = true;
        }
        m_queue.push_front(std::move(again));
    }
    if (front) {
        m_queue.push_front(std::move(r));
    } else {
        m_queue.push_back(std::move(r));
    }
    pump();
}

/// Start the next request if none is in flight (the firmware has a one-slot mailbox).
void ProtocolSession::pump() {
    if (m_current || m_queue.empty() || m_state != LinkState::Connected) {
        return;
    }
    m_current = std::move(m_queue.front());
    m_queue.pop_front();
    m_current->token = nextToken();
    m_current->phase = m_current->kind == Request::Kind::Refresh ? Request::Phase::Readback
                                                                 : Request::Phase::Send;
    m_current->attempts = 0;
    sendCurrent();
}

std::uint16_t ProtocolSession::nextToken() {
    m_token = static_cast<std::uint16_t>(m_token + 1u);
    if (m_token == 0) {
        m_token = 1;
    }
    return m_token;
}

void ProtocolSession::sendCurrent() {
    Request& r = *m_current;
    ++r.attempts;
    ++r.totalAttempts;
    r.deadlineUs = nowUs() + ms(m_o.requestTimeoutMs);
    if (r.kind == Request::Kind::Params || r.phase == Request::Phase::Readback) {
        if (r.kind == Request::Kind::Params && r.phase == Request::Phase::Send) {
            protocol::ParamBatchMsg m;
            m.token = r.token;
            m.count = static_cast<std::uint8_t>(r.group.size());
            for (qsizetype i = 0; i < r.group.size(); ++i) {
                m.entries[static_cast<std::size_t>(i)] = {r.group[i].id, r.group[i].value};
            }
            (void)send(m);
        } else {
            for (const auto& kv : r.readbackPending) {
                if (kv.second) {
                    protocol::ParamGetMsg m;
                    m.id = kv.first;
                    m.token = r.token;
                    (void)send(m);
                }
            }
        }
        return;
    }
    switch (r.command) {
    case Command::SetMode: {
        protocol::ModeSetMsg m;
        m.token = r.token;
        m.mode = static_cast<protocol::ControlMode>(r.arg);
        (void)send(m);
        break;
    }
    case Command::SetReference: {
        protocol::ReferenceProgramMsg m = r.program.toMessage();
        m.token = r.token;
        (void)send(m);
        break;
    }
    case Command::Arm: {
        protocol::ArmMsg m;
        m.token = r.token;
        (void)send(m);
        break;
    }
    case Command::Disarm: {
        protocol::DisarmMsg m;
        m.token = r.token;
        (void)send(m);
        break;
    }
    case Command::ClearFault: {
        protocol::ClearFaultMsg m;
        m.token = r.token;
        m.mask = r.arg;
        (void)send(m);
        break;
    }
    case Command::SaveParams: {
        protocol::SaveParamsMsg m;
        m.token = r.token;
        (void)send(m);
        break;
    }
    case Command::RestoreDefaults: {
        protocol::RestoreDefaultsMsg m;
        m.token = r.token;
        (void)send(m);
        break;
    }
    case Command::PlantReset: {
        protocol::PlantResetMsg m;
        m.token = r.token;
        (void)send(m);
        break;
    }
    }
}

void ProtocolSession::checkTimeouts() {
    if (!m_current || nowUs() < m_current->deadlineUs) {
        return;
    }
    if (m_current->attempts <= m_o.requestRetries) {
        sendCurrent();
        return;
    }
    Request r = std::move(*m_current);
    m_current.reset();
    failRequest(r, QStringLiteral("no answer after %1 attempts").arg(r.totalAttempts), true);
    pump();
}

void ProtocolSession::failRequest(Request& r, const QString& why, bool timedOut) {
    if (r.kind == Request::Kind::Refresh) {
        if (timedOut) {
            emit log(1, QStringLiteral("reading the parameters back after a change on the board: %1").arg(why));
        }
        return;
    }
    if (r.kind == Request::Kind::Params) {
        ParamWriteResult& pr = r.paramResult;
        pr.requestId = r.requestId;
        pr.ok = false;
        pr.timedOut = timedOut;
        pr.attempts = r.totalAttempts;
        if (r.phase == Request::Phase::Readback && r.batchOk) {
            pr.message = QStringLiteral("applied, but %1 for the readback").arg(why);
        } else {
            pr.message = why;
        }
        if (pr.results.isEmpty()) {
            for (const ParamWrite& w : r.group) {
                ParamResult x;
                x.id = w.id;
                x.requested = w.value;
                x.status = protocol::ParamStatus::Ok;
                x.error = why;
                pr.results.push_back(x);
            }
        }
        for (ParamResult& x : pr.results) {
            if (!x.haveInForce && x.error.isEmpty()) {
                x.error = QStringLiteral("no readback");
            }
        }
        emit paramWriteDone(r.requestId, pr);
    } else if (r.phase == Request::Phase::Readback) {
        // the board did it; only the readback is missing
        CommandOutcome o = r.outcome;
        o.timedOut = timedOut;
        o.attempts = r.totalAttempts;
        o.message = QStringLiteral("done, but %1 for the readback of the values").arg(why);
        emit commandDone(r.requestId, o);
    } else {
        CommandOutcome o;
        o.requestId = r.requestId;
        o.command = r.command;
        o.timedOut = timedOut;
        o.attempts = r.totalAttempts;
        o.result = protocol::CommandResult::NotAllowedInState;
        o.message = why;
        emit commandDone(r.requestId, o);
    }
}

void ProtocolSession::failAll(const QString& why) {
    if (m_current) {
        Request r = std::move(*m_current);
        m_current.reset();
        failRequest(r, why, false);
    }
    while (!m_queue.empty()) {
        Request r = std::move(m_queue.front());
        m_queue.pop_front();
        failRequest(r, why, false);
    }
}

} // namespace rwp::links
