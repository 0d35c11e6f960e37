// SPDX-License-Identifier: MIT
#pragma once
// Test harness of the link supervision tests (issue 13): the real `cmglab` and `cmglab-rig`
// binaries as child processes, and a frame-level TCP proxy between them that can drop one
// direction for a time window (one-way outages) or rewrite frames (a drifting device clock, a
// falsified echo, a HelloAck with other field counts, wrong-size telemetry, another protocol
// version, a bad CRC) — what a real misbehaving firmware or a broken cable does.
//
// Processes are bounded by deadlines and killed on timeout; everything binds 127.0.0.1 on
// ephemeral ports. The proxy runs on its own thread; its filter runs there too.

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "devices/protocol/cobs.h"
#include "devices/protocol/crc32c.h"
#include "devices/protocol/frame.h"
#include "devices/protocol/frame_decoder.h"
#include "tests/support/child_process.h"

namespace cmg::linktest {

namespace fs = std::filesystem;
using Json = nlohmann::json;

using cmg::test::Child;
using cmg::test::env;
using cmg::test::readUntil;
using cmg::test::slurp;
using cmg::test::spawn;
using cmg::test::waitFor;

inline std::size_t countOf(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

/// Lines of `text` that contain `needle`.
inline std::size_t linesWith(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) n += line.find(needle) != std::string::npos;
  return n;
}

/// cmglab-rig as a child process; `url` is where it listens.
struct Emulator {
  Child child;
  std::string url;
  std::string stdoutText;
  std::string log;

  /// The emulator's firmware watchdog is widened to 1 s unless `extra` sets --watchdog: on a
  /// loaded 2-core CI machine a process can be descheduled for more than the protocol's 100 ms,
  /// and a trip is now (rightly) a fault. Tests of the watchdog itself set it.
  Emulator(const std::string& rig, std::vector<std::string> extra, const std::string& name) {
    log = (fs::temp_directory_path() / ("cmglab-link-" + name + "-rig.log")).string();
    std::vector<std::string> args = {env("CMGLAB_RIG_BIN"), "--rig", rig};
    if (std::find(extra.begin(), extra.end(), "--watchdog") == extra.end()) {
      args.push_back("--watchdog");
      args.push_back("1000");
    }
    args.insert(args.end(), extra.begin(), extra.end());
    child = spawn(args, log, true);
    stdoutText = readUntil(child.out, "\n", 10.0);
    const auto at = stdoutText.find("listening on ");
    if (at != std::string::npos) {
      url = stdoutText.substr(at + 13);
      url = url.substr(0, url.find('\n'));
    }
  }
  /// SIGTERM, then its final JSON counters.
  Json finish() {
    if (child.pid <= 0) return Json::object();
    ::kill(child.pid, SIGTERM);
    stdoutText = readUntil(child.out, "}}", 5.0, stdoutText);
    waitFor(child.pid, 5.0);
    child.pid = -1;
    ::close(child.out);
    const auto at = stdoutText.find("{\"emulator\"");
    if (at == std::string::npos) return Json::object();
    return Json::parse(stdoutText.substr(at, stdoutText.find('\n', at) - at))["emulator"];
  }
  ~Emulator() {
    if (child.pid > 0) {
      ::kill(child.pid, SIGKILL);
      ::waitpid(child.pid, nullptr, 0);
      ::close(child.out);
    }
  }
};

struct RunResult {
  int exitCode = -1;
  Json summary;
  std::string output;  ///< stderr (and stdout) of cmglab
};

/// `cmglab run --realtime` for `rig` on `device`, `--duration` unless extra says otherwise.
/// The control loop's own deadline watchdog is widened: these tests are about the link.
inline RunResult runCmglab(const std::string& rig, const std::string& device,
                           const std::string& name, std::vector<std::string> extra,
                           double timeout_s = 120.0, int uid = -1) {
  const auto dir = fs::temp_directory_path();
  const std::string summary = (dir / ("cmglab-link-" + name + "-summary.json")).string();
  const std::string log = (dir / ("cmglab-link-" + name + "-run.log")).string();
  fs::remove(summary);
  std::vector<std::string> args = {
      env("CMGLAB_BIN"), "run",   "--rig",        rig,    "--device",        device, "--realtime",
      "--summary",       summary, "--max-missed", "5000", "--stall-timeout", "5"};
  args.insert(args.end(), extra.begin(), extra.end());
  const Child c = spawn(args, log, false, uid);
  RunResult r;
  r.exitCode = waitFor(c.pid, timeout_s);
  r.output = slurp(log);
  if (fs::exists(summary)) {
    try {
      r.summary = Json::parse(slurp(summary));
    } catch (...) {
      r.summary = Json::object();
    }
  }
  return r;
}

/// Events of the summary of a given type.
inline std::vector<Json> eventsOf(const Json& summary, const std::string& type) {
  std::vector<Json> out;
  if (summary.contains("events"))
    for (const auto& e : summary["events"])
      if (e.value("type", "") == type) out.push_back(e);
  return out;
}

// ---- the frame proxy -------------------------------------------------------------------------

enum class Dir { ToDevice, ToHost };

/// One frame in flight, decoded; the filter may change any field.
struct ProxyFrame {
  devices::FrameHeader header;
  std::vector<std::uint8_t> payload;
  bool badCrc = false;  ///< send it with a wrong CRC-32C
};

/// Returns false to drop the frame. `t` is seconds since the host first connected.
using ProxyFilter = std::function<bool(Dir, ProxyFrame&, double t)>;

class FrameProxy {
 public:
  /// `upstream` is "tcp://127.0.0.1:PORT" (the emulator).
  FrameProxy(const std::string& upstream, ProxyFilter filter) : filter_(std::move(filter)) {
    const auto colon = upstream.rfind(':');
    upstreamPort_ = std::atoi(upstream.c_str() + colon + 1);
    listen_ = ::socket(AF_INET, SOCK_STREAM, 0);
    int one = 1;
    ::setsockopt(listen_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    ::bind(listen_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    ::listen(listen_, 4);
    socklen_t len = sizeof a;
    ::getsockname(listen_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { run(); });
  }
  ~FrameProxy() {
    stop_ = true;
    thread_.join();
    closePair();
    ::close(listen_);
  }
  std::string url() const { return "tcp://127.0.0.1:" + std::to_string(port_); }
  int connections() const { return connections_; }

 private:
  void closePair() {
    if (host_ >= 0) ::close(host_);
    if (device_ >= 0) ::close(device_);
    host_ = device_ = -1;
  }
  static void sendAll(int fd, const std::uint8_t* p, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL);
      if (w <= 0) return;
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }
  double now() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  void forward(Dir dir, const devices::FrameView& f) {
    ProxyFrame pf;
    pf.header = f.header;
    pf.payload.assign(f.payload, f.payload + f.payloadSize);
    if (filter_ && !filter_(dir, pf, now())) return;
    std::uint8_t raw[devices::kMaxFrameSize];
    raw[0] = pf.header.version;
    raw[1] = static_cast<std::uint8_t>(pf.header.type);
    raw[2] = static_cast<std::uint8_t>(pf.header.sequence);
    raw[3] = static_cast<std::uint8_t>(pf.header.sequence >> 8);
    for (int i = 0; i < 4; ++i)
      raw[4 + i] = static_cast<std::uint8_t>(pf.header.timestamp_us >> (8 * i));
    const std::size_t n = std::min(pf.payload.size(), devices::kMaxPayload);
    raw[8] = static_cast<std::uint8_t>(n);
    raw[9] = static_cast<std::uint8_t>(n >> 8);
    if (n > 0)  // an empty payload's data() may be null, which memcpy must not get
      std::memcpy(raw + devices::kFrameHeaderSize, pf.payload.data(), n);
    const std::size_t body = devices::kFrameHeaderSize + n;
    std::uint32_t crc = devices::crc32c(raw, body);
    if (pf.badCrc) crc ^= 0x00010000u;
    for (int i = 0; i < 4; ++i) raw[body + i] = static_cast<std::uint8_t>(crc >> (8 * i));
    std::uint8_t wire[devices::kMaxWireFrameSize];
    const std::size_t w = devices::cobsEncode(raw, body + devices::kFrameCrcSize, wire);
    wire[w] = 0;
    sendAll(dir == Dir::ToDevice ? device_ : host_, wire, w + 1);
  }
  void run() {
    std::uint8_t buf[4096];
    while (!stop_) {
      pollfd p[3] = {{listen_, POLLIN, 0}, {host_, POLLIN, 0}, {device_, POLLIN, 0}};
      if (::poll(p, 3, 20) <= 0) continue;
      if (p[0].revents & POLLIN) {
        const int h = ::accept(listen_, nullptr, nullptr);
        if (h >= 0) {
          closePair();
          host_ = h;
          device_ = ::socket(AF_INET, SOCK_STREAM, 0);
          sockaddr_in a{};
          a.sin_family = AF_INET;
          a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
          a.sin_port = htons(static_cast<std::uint16_t>(upstreamPort_));
          int one = 1;
          ::setsockopt(host_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
          ::setsockopt(device_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
          if (::connect(device_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) closePair();
          if (connections_++ == 0) t0_ = std::chrono::steady_clock::now();
          toDevice_ = devices::FrameDecoder();
          toHost_ = devices::FrameDecoder();
        }
        continue;
      }
      for (int i = 1; i < 3; ++i) {
        if (!(p[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        const ssize_t n = ::recv(p[i].fd, buf, sizeof buf, 0);
        if (n <= 0) {
          closePair();
          break;
        }
        const Dir dir = i == 1 ? Dir::ToDevice : Dir::ToHost;
        auto& decoder = dir == Dir::ToDevice ? toDevice_ : toHost_;
        decoder.feed(buf, static_cast<std::size_t>(n),
                     [&](const devices::FrameView& f) { forward(dir, f); });
      }
    }
  }

  ProxyFilter filter_;
  int upstreamPort_ = 0;
  int listen_ = -1;
  int port_ = 0;
  int host_ = -1;
  int device_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<int> connections_{0};
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  devices::FrameDecoder toDevice_, toHost_;
  std::thread thread_;
};

/// u32 little-endian at `off` of a payload.
inline std::uint32_t getU32(const std::vector<std::uint8_t>& p, std::size_t off) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= std::uint32_t(p[off + i]) << (8 * i);
  return v;
}
inline void putU32(std::vector<std::uint8_t>& p, std::size_t off, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[off + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace cmg::linktest
