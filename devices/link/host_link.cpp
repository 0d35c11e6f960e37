#include "devices/link/host_link.h"

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>

#include <boost/asio/post.hpp>

#include "core/common/display_text.h"
#include "devices/protocol/byte_io.h"

namespace cmg::devices {

namespace asio = boost::asio;
using boost::system::error_code;

namespace {
std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

std::string hex32(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08" PRIx32, v);
  return b;
}
}  // namespace

HostLink::HostLink(asio::io_context& io, DeviceUrl url, const WireSchema& schema,
                   const LinkClock& clock, HostLinkOptions options,
                   TripleBuffer<LinkSnapshot>& telemetry, TripleBuffer<CommandSnapshot>& commands)
    : io_(io),
      url_(std::move(url)),
      schema_(schema),
      schemaHash_(schema.hash()),
      clock_(clock),
      options_(std::move(options)),
      telemetryOut_(telemetry),
      commandsIn_(commands),
      openTimer_(io),
      reconnectTimer_(io),
      tickTimer_(io) {
  stats_.setPeriod(options_.framePeriod_s);
}

std::uint32_t HostLink::hostUs() const noexcept {
  return static_cast<std::uint32_t>(clock_.nowNs() / 1000);
}

void HostLink::start() {
  asio::post(io_, [this] {
    connect();
    armTick();
  });
}

void HostLink::stop() {
  asio::post(io_, [this] {
    // Hand the device the last command (the owner wrote zeros) before closing: the firmware
    // watchdog would zero it too, but only after its timeout.
    if (phase_ == Phase::Streaming && commandsIn_.fetch()) {
      std::uint8_t payload[kMaxPayload];
      sendFrame(MessageType::Command, payload,
                schema_.packCommand(commandsIn_.readSlot().raw, payload, sizeof payload));
    }
    phase_ = Phase::Stopped;
    openTimer_.cancel();
    reconnectTimer_.cancel();
    tickTimer_.cancel();
    working_.linkUp = false;
    publish();
    if (!writing_) closeAfterStop();
  });
}

void HostLink::closeAfterStop() {
  ++generation_;
  if (stream_) stream_->close();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
  }
  changed_.notify_all();
}

bool HostLink::waitStopped(double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, seconds(timeout_s), [this] { return stopped_; });
}

std::pair<HandshakeOutcome, std::string> HostLink::waitFirstHandshake(double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, seconds(timeout_s),
                    [this] { return outcome_ != HandshakeOutcome::Pending; });
  if (outcome_ == HandshakeOutcome::Pending)
    return {outcome_, lastError_.empty() ? "no answer to hello" : lastError_};
  return {outcome_, outcomeText_};
}

std::vector<std::string> HostLink::events() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return events_;
}

HelloAckMsg HostLink::capabilities() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return capabilities_;
}

void HostLink::event(const std::string& text) {
  if (options_.printEvents) std::fprintf(stderr, "cmglab: device %s: %s\n", url_.text.c_str(), text.c_str());
  std::lock_guard<std::mutex> lock(mutex_);
  events_.push_back(text);
  lastError_ = text;
}

void HostLink::publish() {
  const DecoderCounters& c = decoder_.counters();
  working_.crcErrors = c.crcErrors;
  working_.resyncs = c.resyncs;
  working_.sequenceGaps = sequence_.lost();
  working_.lateFrames = sequence_.late();
  working_.latency_s = stats_.latencyMean_s();
  working_.jitter_s = stats_.jitter_s();
  telemetryOut_.writeSlot() = working_;
  telemetryOut_.publish();
}

void HostLink::connect() {
  if (phase_ == Phase::Stopped || phase_ == Phase::Refused) return;
  const std::uint64_t gen = ++generation_;
  phase_ = Phase::Opening;
  stream_ = makeByteStream(io_, url_);
  decoder_.reset();
  sequence_.reset();
  stats_.breakInterval();
  txQueue_.clear();
  writing_ = false;
  lastTimedHeartbeatNs_ = -1;
  // One timer covers open + hello: a device that accepts the connection but never answers is
  // as useless as one that refuses it.
  openTimer_.expires_after(seconds(std::min(1.0, std::max(0.2, url_.connectTimeout_s / 3))));
  openTimer_.async_wait([this, gen](const error_code& ec) {
    if (ec || gen != generation_) return;
    if (phase_ == Phase::Opening || phase_ == Phase::AwaitHelloAck ||
        phase_ == Phase::AwaitInitialAcks)
      dropConnection(phase_ == Phase::Opening ? "connect timed out"
                                              : "no answer to hello (is a cmglab firmware for rig '" +
                                                    schema_.rig + "' at the other end?)");
  });
  stream_->asyncOpen([this, gen](const error_code& ec) { onOpened(ec, gen); });
}

void HostLink::onOpened(const error_code& ec, std::uint64_t gen) {
  if (gen != generation_) return;
  if (ec) return dropConnection("cannot open " + stream_->describe() + ": " + ec.message());
  phase_ = Phase::AwaitHelloAck;
  readMore(gen);
  HelloMsg hello;
  hello.schemaHash = schemaHash_;
  hello.hostTime_us = helloTime_us_ = hostUs();
  hello.framePeriod_us = static_cast<std::uint32_t>(std::lround(options_.framePeriod_s * 1e6));
  hello.rig = schema_.rig;
  std::uint8_t payload[kMaxPayload];
  const std::size_t n = encodeHello(hello, payload, sizeof payload);
  sendFrame(MessageType::Hello, payload, n);
}

void HostLink::readMore(std::uint64_t gen) {
  stream_->asyncReadSome(rxBuf_, sizeof rxBuf_, [this, gen](const error_code& ec, std::size_t n) {
    if (gen != generation_) return;
    if (ec) return dropConnection("link lost: " + ec.message());
    decoder_.feed(rxBuf_, n, [this](const FrameView& f) { onFrame(f); });
    if (gen == generation_ && phase_ != Phase::Refused && phase_ != Phase::Stopped) readMore(gen);
  });
}

void HostLink::onFrame(const FrameView& frame) {
  lastRxNs_ = clock_.nowNs();
  // Sequence numbers count every frame the device sends (telemetry, heartbeats, acks), so gaps
  // are tracked over all of them; a late telemetry frame is discarded below.
  lastSequenceResult_ = sequence_.accept(frame.header.sequence);
  switch (frame.header.type) {
    case MessageType::HelloAck:
      if (phase_ == Phase::AwaitHelloAck) onHelloAck(frame);
      break;
    case MessageType::Reject: {
      RejectMsg r;
      if (!decodeReject(frame.payload, frame.payloadSize, r)) r.reason = "(malformed reject)";
      // Device-supplied text is shown escaped and bounded (no terminal injection).
      const std::string reason = core::displayText(r.reason);
      std::string why = "device refused the connection: " + reason;
      if (r.code == RejectCode::SchemaMismatch)
        why = "firmware refused hello: schema hash mismatch (host " + hex32(schemaHash_) +
              ", firmware " + hex32(r.deviceSchemaHash) + "): " + reason;
      refuse(HandshakeOutcome::Refused, why);
      break;
    }
    case MessageType::SetInitialAck: {
      if (phase_ != Phase::AwaitInitialAcks) break;
      SetInitialAckMsg a;
      if (!decodeSetInitialAck(frame.payload, frame.payloadSize, a) || !a.accepted) {
        const auto& [name, value] = options_.initials.at(std::min<std::size_t>(
            a.requestId, options_.initials.size() - 1));
        refuse(HandshakeOutcome::InputRefused, "emulator refused initial value " + name + " = " +
                                                   std::to_string(value) + ": " +
                                                   core::displayText(a.reason));
        break;
      }
      if (--pendingAcks_ == 0) sendStart();
      break;
    }
    case MessageType::Telemetry:
      if (phase_ == Phase::Streaming) onTelemetry(frame);
      break;
    case MessageType::Heartbeat:
      // Refreshes lastRxNs_ (keeps the connection, not the data, alive). An 8-byte payload is
      // the echo of a timed heartbeat: the round trip with the smallest delay gives the best
      // clock offset (NTP's minimum filter), which the latency statistic depends on.
      if (frame.payloadSize == 8) {
        ByteReader r(frame.payload, frame.payloadSize);
        const std::uint32_t echo = r.u32();
        const std::uint32_t device = r.u32();
        const std::int32_t rtt = static_cast<std::int32_t>(hostUs() - echo);
        if (rtt >= 0 && rtt < bestRtt_us_) {
          bestRtt_us_ = rtt;
          clockOffset_us_ = device - (echo + static_cast<std::uint32_t>(rtt / 2));
        }
      }
      break;
    default:
      break;  // host-bound traffic of an unknown type is ignored (forward compatibility)
  }
}

void HostLink::onHelloAck(const FrameView& frame) {
  HelloAckMsg ack;
  if (!decodeHelloAck(frame.payload, frame.payloadSize, ack))
    return dropConnection("malformed HelloAck");
  const std::uint32_t now = hostUs();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    capabilities_ = ack;
  }
  if (ack.schemaHash != schemaHash_)
    return refuse(HandshakeOutcome::Refused,
                  "firmware '" + core::displayText(ack.firmware) + "' has schema hash " + hex32(ack.schemaHash) +
                      " but this host speaks " + hex32(schemaHash_) + " for rig '" + schema_.rig +
                      "' (protocol " + std::to_string(kProtocolVersion) +
                      "): payload layouts differ, refusing the device");
  if (ack.rig != schema_.rig)
    return refuse(HandshakeOutcome::Refused,
                  "firmware is for rig '" + core::displayText(ack.rig) + "', not '" + schema_.rig + "'");
  // NTP-style offset: the device stamped its clock roughly half-way through the round trip.
  const std::int32_t rtt = static_cast<std::int32_t>(now - ack.echoHostTime_us);
  const std::uint32_t mid = ack.echoHostTime_us + static_cast<std::uint32_t>(rtt / 2);
  clockOffset_us_ = ack.deviceTime_us - mid;
  bestRtt_us_ = rtt >= 0 ? rtt : INT32_MAX;
  if (ack.framePeriod_us > 0) stats_.setPeriod(ack.framePeriod_us * 1e-6);
  event("connected (" + stream_->describe() + ", firmware '" + core::displayText(ack.firmware) +
        "', schema " +
        hex32(ack.schemaHash) + ", frame period " + std::to_string(ack.framePeriod_us) +
        " us, round trip " + std::to_string(rtt) + " us)");

  if (firstSession_ && !options_.initials.empty()) {
    if (!(ack.flags & kCapEmulator)) {
      std::string list;
      for (const auto& [name, value] : options_.initials)
        list += (list.empty() ? "" : ", ") + name + "=" + std::to_string(value);
      return refuse(HandshakeOutcome::InputRefused,
                    "initial values (" + list + ") need the simulation or cmglab-rig; firmware '" +
                        core::displayText(ack.firmware) +
                        "' is real hardware and cannot be set to a state: "
                        "position the rig by hand and drop the sequence's \"initial\" block");
    }
    phase_ = Phase::AwaitInitialAcks;
    pendingAcks_ = options_.initials.size();
    for (std::size_t i = 0; i < options_.initials.size(); ++i) {
      SetInitialMsg m;
      m.requestId = static_cast<std::uint16_t>(i);
      m.signal = options_.initials[i].first;
      m.value = options_.initials[i].second;
      std::uint8_t payload[kMaxPayload];
      sendFrame(MessageType::SetInitial, payload, encodeSetInitial(m, payload, sizeof payload));
    }
    return;
  }
  sendStart();
}

void HostLink::sendStart() {
  StartMsg start;
  start.resetPlant = firstSession_ ? 1 : 0;
  std::uint8_t payload[8];
  sendFrame(MessageType::Start, payload, encodeStart(start, payload, sizeof payload));
  phase_ = Phase::Streaming;
  openTimer_.cancel();
  firstSession_ = false;
  backoff_s_ = 0.05;
  working_.linkUp = true;
  ++working_.connections;
  publish();
}

void HostLink::onTelemetry(const FrameView& frame) {
  std::uint8_t status = 0;
  std::int32_t raw[kMaxWireFields];
  if (!schema_.unpackTelemetry(frame.payload, frame.payloadSize, status, raw)) {
    event("telemetry frame of " + std::to_string(frame.payloadSize) + " bytes, schema says " +
          std::to_string(schema_.telemetryPayloadSize()) + ": discarded");
    return;
  }
  if (lastSequenceResult_ < 0) {
    publish();  // late/duplicate: counted, values not taken
    return;
  }
  const std::uint32_t rxUs = static_cast<std::uint32_t>(lastRxNs_ / 1000);
  const std::int32_t latency_us =
      static_cast<std::int32_t>(rxUs - frame.header.timestamp_us + clockOffset_us_);
  stats_.onFrame(lastRxNs_, latency_us * 1e-6);
  std::copy(raw, raw + schema_.telemetry.size(), working_.raw);
  working_.status = status;
  working_.sequence = frame.header.sequence;
  working_.deviceTime_us = frame.header.timestamp_us;
  working_.lastFrameNs = lastRxNs_;
  ++working_.frames;
  if (status & kStatusFirmwareWatchdog) ++working_.firmwareWatchdogFrames;
  publish();
  bool notify = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (outcome_ == HandshakeOutcome::Pending) {
      outcome_ = HandshakeOutcome::Ready;
      notify = true;
    }
  }
  if (notify) changed_.notify_all();
}

void HostLink::sendFrame(MessageType type, const std::uint8_t* payload, std::size_t size) {
  if (!stream_) return;
  FrameHeader h;
  h.type = type;
  h.sequence = txSequence_++;
  h.timestamp_us = hostUs();
  std::vector<std::uint8_t> wire(kMaxWireFrameSize);
  wire.resize(encodeFrame(h, payload, size, wire.data()));
  // A stalled link (slow serial line) must not grow memory without bound: keep the newest.
  if (txQueue_.size() >= 64) {
    // The front is the frame being written while writing_: drop the next-oldest instead.
    txQueue_.erase(txQueue_.begin() + (writing_ ? 1 : 0));
    ++txDropped_;
  }
  txQueue_.push_back(std::move(wire));
  ++working_.framesSent;
  lastTxNs_ = clock_.nowNs();
  flushTx();
}

void HostLink::flushTx() {
  if (writing_ || txQueue_.empty() || !stream_) return;
  writing_ = true;
  const std::uint64_t gen = generation_;
  auto& front = txQueue_.front();
  stream_->asyncWrite(front.data(), front.size(), [this, gen](const error_code& ec, std::size_t) {
    if (gen != generation_) return;
    writing_ = false;
    if (phase_ == Phase::Stopped) {
      txQueue_.pop_front();
      if (ec || txQueue_.empty()) return closeAfterStop();
      return flushTx();
    }
    if (ec) return dropConnection("write failed: " + ec.message());
    txQueue_.pop_front();
    flushTx();
  });
}

void HostLink::armTick() {
  const double period = std::max(0.0005, options_.framePeriod_s / 2);
  tickTimer_.expires_after(seconds(period));
  tickTimer_.async_wait([this](const error_code& ec) {
    if (ec || phase_ == Phase::Stopped) return;
    tick();
    armTick();
  });
}

void HostLink::tick() {
  if (phase_ != Phase::Streaming) return;
  const std::int64_t now = clock_.nowNs();
  if (commandsIn_.fetch()) {
    std::uint8_t payload[kMaxPayload];
    const std::size_t n = schema_.packCommand(commandsIn_.readSlot().raw, payload, sizeof payload);
    sendFrame(MessageType::Command, payload, n);
  } else if (lastTxNs_ < 0 || now - lastTxNs_ > 100'000'000) {
    sendFrame(MessageType::Heartbeat, nullptr, 0);
  }
  if (lastTimedHeartbeatNs_ < 0 || now - lastTimedHeartbeatNs_ > 250'000'000) {
    lastTimedHeartbeatNs_ = now;
    std::uint8_t payload[4];
    ByteWriter w(payload, sizeof payload);
    w.u32(hostUs());
    sendFrame(MessageType::Heartbeat, payload, w.size());
  }
  if (lastRxNs_ >= 0 && now - lastRxNs_ > static_cast<std::int64_t>(options_.silenceReconnect_s * 1e9))
    dropConnection("nothing received for " + std::to_string(options_.silenceReconnect_s) + " s");
}

void HostLink::dropConnection(const std::string& why) {
  if (phase_ == Phase::Stopped || phase_ == Phase::Refused) return;
  ++generation_;
  openTimer_.cancel();
  if (stream_) stream_->close();
  const bool wasUp = working_.linkUp;
  working_.linkUp = false;
  stats_.breakInterval();
  publish();
  phase_ = Phase::Idle;
  lastRxNs_ = -1;
  event(why + (wasUp ? " (link down)" : "") + "; reconnecting in " + std::to_string(backoff_s_) + " s");
  reconnectTimer_.expires_after(seconds(backoff_s_));
  backoff_s_ = std::min(2.0, backoff_s_ * 2);
  reconnectTimer_.async_wait([this](const error_code& ec) {
    if (!ec) connect();
  });
}

void HostLink::refuse(HandshakeOutcome outcome, const std::string& why) {
  ++generation_;
  phase_ = Phase::Refused;
  openTimer_.cancel();
  reconnectTimer_.cancel();
  if (stream_) stream_->close();
  working_.linkUp = false;
  publish();
  event(why);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (outcome_ == HandshakeOutcome::Pending) {
      outcome_ = outcome;
      outcomeText_ = why;
    }
  }
  changed_.notify_all();
}

}  // namespace cmg::devices
