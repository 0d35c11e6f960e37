#include "app/gui/run_controller.h"

#include <cmath>

#include "app/gui/event_text.h"
#include "core/common/errors.h"
#include "core/rig/device_factory.h"
#include "core/rigs/rig_catalog.h"

namespace cmg::app {

namespace {
// 50 Hz: within the 30–60 Hz the design asks for; one replot per frame.
constexpr int kFramePeriodMs = 20;
// A quarter of a second of frames at 1 kHz is 250; 8192 leaves the GUI thread a few seconds of
// slack (a modal dialog, a slow replot) before the loop starts counting drops.
constexpr std::size_t kGuiFrameCapacity = 8192;
}  // namespace

RunController::RunController(QObject* parent) : QObject(parent) {
  runsDir_ = QString::fromStdString(core::defaultRunsDir());
  timer_.setInterval(kFramePeriodMs);
  timer_.setTimerType(Qt::PreciseTimer);
  connect(&timer_, &QTimer::timeout, this, &RunController::poll);
  timer_.start();
}

RunController::~RunController() {
  timer_.stop();
  if (loop_) {
    loop_->post(core::CommandType::Quit);
    loop_->join();
  }
  finishRecording();
  if (session_) session_->deactivate();
}

QString RunController::setRig(const QString& rig) {
  try {
    auto probe = core::makeRig(rig.toStdString());
    core::ParameterRegistry params = core::loadRigParameters(rig.toStdString());
    teardown();
    rig_ = rig;
    params_ = std::move(params);
    // Before anything else hears of the new rig: views holding indices into the old registry
    // (the parameter panel) must rebuild first.
    Q_EMIT parametersReplaced();
    sequence_.reset();
    sequenceFile_.clear();
    // Until a run is armed the plots know the rig's own signals (empty buffer).
    layout_ = probe->signals();
    buffer_ = std::make_unique<widgets::TelemetryBuffer>(layout_.size(), 16);
    status_ = {};
    faultText_.clear();
    Q_EMIT armed();
    Q_EMIT statusChanged();
    return {};
  } catch (const std::exception& e) {
    return QString::fromUtf8(e.what());
  }
}

QString RunController::loadSequence(const QString& path) {
  if (rig_.isEmpty()) return tr("select a rig first");
  if (loop_ && !(ended_ || status_.state == core::LoopState::Idle))
    return tr("a run is in progress: abort it before loading another sequence");
  try {
    auto seq = std::make_shared<core::Sequence>(core::parseSequenceFile(path.toStdString()));
    if (seq->rig != rig_.toStdString())
      throw core::InputError(path.toStdString() + ": sequence is for rig '" + seq->rig + "', not '" +
                             rig_.toStdString() + "'");
    // Validate the "set" values against a copy first: a bad entry changes nothing.
    core::ParameterRegistry check = params_;
    for (const auto& [index, value] : core::sequenceParameterValues(*seq, check)) check.set(index, value);
    params_ = std::move(check);
    sequence_ = seq;
    sequenceFile_ = path;
  } catch (const std::exception& e) {
    return QString::fromUtf8(e.what());
  }
  Q_EMIT logLine(-1, 0, tr("sequence loaded: %1 (%2)").arg(QString::fromStdString(sequence_->name), path));
  if (connected()) return arm();
  return {};
}

QString RunController::connectDevice(const QString& url) {
  if (rig_.isEmpty()) return tr("select a rig first");
  url_ = url.trimmed().isEmpty() ? QStringLiteral("sim") : url.trimmed();
  return arm();
}

QString RunController::arm() {
  teardown();
  try {
    auto rig = core::makeRig(rig_.toStdString());
    auto device = core::makeDevice(url_.toStdString(), *rig);
    auto session = std::make_unique<core::ControlSession>(std::move(rig), std::move(device), params_, rateHz_);
    session->configure();
    if (sequence_) {
      // A fresh copy per run: binding writes indices into it, and the old session may still
      // reference the previous one until it is destroyed.
      auto seq = std::make_shared<core::Sequence>(core::parseSequenceFile(sequenceFile_.toStdString()));
      for (const auto& iv : seq->initial) session->setInitial(iv.name, iv.value.get<double>());
      session->loadSequence(seq, true);
    }
    session->activate();
    core::ControlLoopConfig config;
    // A real device runs on the wall clock whatever the preview setting: its firmware does.
    config.realtime = realtime_ || !session->device().isSimulated();
    config.rtPriority = rtPriority_;
    config.autoStart = false;        // Start is the user's deliberate act
    config.endOnSequenceEnd = true;  // the checks are judged when the sequence ends
    config.endWhenSafe = false;      // a trip stays Faulted (latched) until Reset
    auto loop = std::make_unique<core::ControlLoop>(*session, clock_, config);
    // Real time: the GUI's queue may drop (it never holds up the loop). As fast as possible: it
    // is lossless, so that the plots show the whole run rather than the frames that happened to
    // fit (the loop then waits for the 50 Hz drain, at most ~400 k frames/s: still hundreds of
    // times real time).
    core::ConsumerOptions guiOptions;
    guiOptions.frameCapacity = kGuiFrameCapacity;
    guiOptions.lossless = !config.realtime;
    consumer_ = &loop->addConsumer("gui", guiOptions);
    // The recorder's queue: 8 s of frames, lossless (never drops in an as-fast-as-possible run).
    core::ConsumerOptions recordOptions;
    recordOptions.frameCapacity = static_cast<std::size_t>(8.0 * session->rateHz()) + 1024;
    recordOptions.lossless = true;
    recordConsumer_ = &loop->addConsumer("recorder", recordOptions);
    layout_ = loop->frameLayout();
    const auto capacity = static_cast<std::size_t>(std::max(1.0, history_s_ * session->rateHz()));
    buffer_ = std::make_unique<widgets::TelemetryBuffer>(layout_.size(), capacity);
    session_ = std::move(session);
    loop_ = std::move(loop);
    loop_->start();
  } catch (const std::exception& e) {
    loop_.reset();
    if (session_) session_->deactivate();
    session_.reset();
    consumer_ = nullptr;
    recordConsumer_ = nullptr;
    Q_EMIT statusChanged();
    return QString::fromUtf8(e.what());
  }
  ended_ = false;
  quitting_ = false;
  status_ = {};
  faultText_.clear();
  Q_EMIT logLine(-1, 0, tr("armed %1 on %2 at %3 Hz%4").arg(rig_, url_).arg(rateHz_)
                            .arg(sequence_ ? tr(", sequence '%1'").arg(QString::fromStdString(sequence_->name)) : QString()));
  Q_EMIT armed();
  Q_EMIT statusChanged();
  return {};
}

void RunController::teardown() {
  if (loop_ && recorder_) {
    // A recorded run being torn down (rig change): let it end through its controlled stop.
    loop_->post(core::CommandType::Quit);
  }
  if (loop_) {
    // Only called when nothing moves (Idle, ended) or on rig change: Quit from Idle is immediate;
    // from a moving state the loop finishes the controlled stop first.
    loop_->post(core::CommandType::Quit);
    loop_->join();
    if (recorder_) {
      drainEvents();
    } else if (consumer_) {
      // Armed but never started (re-armed for a new sequence, rig change): its Idle → Finished
      // is not a run the user made, so the log does not show it ending.
      core::Event e;
      while (consumer_->events().tryPop(e)) {
      }
    }
    finishRecording();
    loop_.reset();
  }
  consumer_ = nullptr;
  recordConsumer_ = nullptr;
  if (session_) session_->deactivate();
  session_.reset();
  ended_ = false;
  quitting_ = false;
}

void RunController::disconnectDevice() {
  if (!loop_) {
    teardown();
    url_ = QStringLiteral("sim");
    Q_EMIT statusChanged();
    return;
  }
  quitting_ = true;
  loop_->post(core::CommandType::Quit);
  Q_EMIT logLine(status_.t, 0, tr("disconnecting %1…").arg(url_));
}

QString RunController::start() {
  if (!connected()) return tr("not connected: connect a device first");
  if (ended_) {  // the previous run ended: a new run starts from the initial state
    const QString error = arm();
    if (!error.isEmpty()) return error;
  }
  if (status_.state != core::LoopState::Idle && loop_ && !loop_->done()) {
    // status_ may lag one publish interval behind; the loop refuses a wrong Start itself.
  }
  if (!recorder_) {
    const QString error = startRecording();
    if (!error.isEmpty()) Q_EMIT logLine(-1, 2, tr("not recording: %1").arg(error));
  }
  if (!loop_->post(core::CommandType::Start)) return tr("command queue full");
  return {};
}

QString RunController::startRecording() {
  if (!loop_ || !recordConsumer_ || !session_) return tr("not armed");
  try {
    core::RunInfoInput info;
    info.rig = rig_.toStdString();
    info.device = url_.toStdString();
    if (sequence_) {
      info.sequence = sequence_->name;
      info.sequenceFile = sequenceFile_.toStdString();
    }
    info.period_s = session_->dt();
    info.realtime = realtime_ || !session_->device().isSimulated();
    core::EventNames names;
    names.params = &session_->parameters();
    names.limits = session_->rig().limits();
    names.sequence = session_->sequence();
    recorder_ = std::make_unique<core::Recorder>(runsDir_.toStdString(), info, loop_->frameLayout(),
                                                 session_->parameters(), names, *recordConsumer_);
    recorder_->start();
    lastRunDir_ = QString::fromStdString(recorder_->dir());
    Q_EMIT logLine(-1, 0, tr("recording to %1").arg(lastRunDir_));
  } catch (const std::exception& e) {
    recorder_.reset();
    return QString::fromUtf8(e.what());
  }
  return {};
}

void RunController::finishRecording() {
  if (!recorder_) return;
  // Status for meta.json: the loop's end state, "failed" when a check failed.
  std::string status = "completed";
  nlohmann::json summary = nlohmann::json::object();
  if (session_) {
    nlohmann::json checks = nlohmann::json::array();
    bool allPass = true;
    for (const auto& c : session_->checks().results()) {
      checks.push_back({{"name", c.name}, {"pass", c.pass},
                        {"value", std::isfinite(c.value) ? nlohmann::json(c.value) : nlohmann::json()},
                        {"limit", c.limitText()}});
      allPass = allPass && c.pass;
    }
    summary["checks"] = checks;
    if (session_->fault() != core::FaultCode::None) status = "aborted";
    else if (!allPass) status = "failed";
  }
  if (status_.state == core::LoopState::Aborted) status = "aborted";
  try {
    recorder_->finish(status, summary);
  } catch (const std::exception& e) {
    Q_EMIT logLine(-1, 2, tr("recording not finished cleanly: %1").arg(QString::fromUtf8(e.what())));
  }
  recorder_.reset();
}

QString RunController::pause(bool paused) {
  if (!loop_) return tr("not connected");
  loop_->post(paused ? core::CommandType::Pause : core::CommandType::Resume);
  return {};
}

QString RunController::step() {
  if (!loop_) return tr("not connected");
  loop_->post(core::CommandType::Step);
  return {};
}

QString RunController::abort() {
  if (!loop_) return tr("not connected");
  loop_->post(core::CommandType::Abort);
  return {};
}

QString RunController::stop() {
  if (!loop_ || loop_->done()) return tr("nothing is running");
  loop_->post(core::CommandType::Stop);
  return {};
}

QString RunController::reset() {
  if (!loop_) return tr("not connected");
  loop_->post(core::CommandType::Reset);
  return {};
}

QString RunController::requestParameter(std::size_t index, double value) {
  if (index >= params_.size()) return tr("bad parameter index");
  if (loop_ && !loop_->done()) {
    const std::string reason = loop_->requestParameter(index, value);
    if (!reason.empty()) return QString::fromStdString(reason);
  } else {
    const std::string reason = params_.validate(index, value);
    if (!reason.empty()) return QString::fromStdString(reason);
  }
  params_.set(index, value);  // the next arm starts with it too
  return {};
}

QString RunController::stateName() const {
  if (!loop_) return connected() ? stateTitle(status_.state) : tr("Disconnected");
  return stateTitle(status_.state);
}

std::uint64_t RunController::framesDropped() const { return consumer_ ? consumer_->frameDrops() : 0; }

QString RunController::scheduling() const {
  if (!loop_ || !loop_->schedulingApplied()) return {};
  return QString::fromStdString(loop_->scheduling());
}

QString RunController::linkText() const {
  if (!session_) return tr("no device");
  if (session_->device().isSimulated()) return tr("simulated twin");
  // Device health is a control-thread call; the device's link statistics arrive as signals.
  const auto up = layout_.find("link.up");
  if (up && buffer_ && !buffer_->empty())
    return buffer_->value(*up, buffer_->size() - 1) > 0.5 ? tr("link up") : tr("LINK DOWN");
  return faultText_.contains("link", Qt::CaseInsensitive) ? tr("LINK LOST") : tr("link: %1").arg(url_);
}

void RunController::drainEvents() {
  if (!consumer_ || !session_) return;
  core::Event e;
  while (consumer_->events().tryPop(e)) {
    const EventLine line = describeEvent(e, *session_);
    Q_EMIT logLine(e.t, line.level, line.text);
    switch (e.code) {
      case core::EventCode::StepStarted: Q_EMIT stepStarted(static_cast<int>(e.index), static_cast<int>(e.a)); break;
      case core::EventCode::StepFinished:
        Q_EMIT stepFinished(static_cast<int>(e.index),
                            QString::fromLatin1(core::toString(static_cast<core::StepStatus>(static_cast<int>(e.a)))));
        break;
      case core::EventCode::CheckResult: Q_EMIT checkResult(static_cast<int>(e.index), e.a > 0.5, e.b); break;
      case core::EventCode::ParameterApplied:
        if (e.index < params_.size() && params_.validate(e.index, e.b).empty()) params_.set(e.index, e.b);
        Q_EMIT parameterApplied(static_cast<int>(e.index), e.b);
        break;
      case core::EventCode::FaultLatched: faultText_ = line.text.mid(line.text.indexOf(':') + 2); break;
      case core::EventCode::FaultReset: faultText_.clear(); break;
      default: break;
    }
  }
}

void RunController::drainFrames() {
  if (!consumer_ || !buffer_) return;
  auto& frames = consumer_->frames();
  while (const double* f = frames.front()) {
    buffer_->append(f[core::FrameQueue::kTimeField], f + core::FrameQueue::kFirstSignal);
    frames.pop();
  }
}

void RunController::poll() {
  drainFrames();
  const core::LoopState before = status_.state;
  const bool latchedBefore = status_.latched;
  if (loop_) status_ = loop_->status();
  drainEvents();
  finishIfDone();
  if (status_.state != before || status_.latched != latchedBefore) Q_EMIT statusChanged();
  Q_EMIT frame();
}

void RunController::finishIfDone() {
  if (!loop_ || !loop_->done()) return;
  // The control thread has ended: join it (immediate) and keep the session for the results.
  loop_->join();
  status_ = loop_->status();
  status_.state = loop_->state();
  drainFrames();
  drainEvents();
  finishRecording();
  session_->deactivate();
  loop_.reset();
  consumer_ = nullptr;
  recordConsumer_ = nullptr;
  ended_ = true;
  if (quitting_) {
    quitting_ = false;
    session_.reset();
    Q_EMIT logLine(-1, 0, tr("disconnected"));
  }
  Q_EMIT statusChanged();
}

}  // namespace cmg::app
