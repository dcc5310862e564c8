#include "app/cli/cli_bench_stream.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>
#include <vector>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "app/interface/interface_server.h"
#include "app/worker/planner_worker.h"
#include "core/base/config_error.h"
#include "core/base/exit_codes.h"
#include "core/world/scenario.h"
#include "devices/realtime.h"

namespace tendril::app {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
  size_t n = 0;
};

Percentiles Of(std::vector<double> v) {
  Percentiles p;
  p.n = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  p.p50 = v[v.size() / 2];
  p.p99 = v[std::min(v.size() - 1, static_cast<size_t>(0.99 * static_cast<double>(v.size())))];
  p.max = v.back();
  return p;
}

// One request and its reply's "seq" (0 on an error reply); false when no reply came in 1 s.
bool Request(zmq::socket_t& req, const std::string& text, uint64_t* seq, bool* busy) {
  req.send(zmq::buffer(text), zmq::send_flags::none);
  zmq::pollitem_t item{req.handle(), 0, ZMQ_POLLIN, 0};
  if (zmq::poll(&item, 1, std::chrono::milliseconds(1000)) == 0) return false;
  zmq::message_t m;
  (void)req.recv(m);
  const std::string r = m.to_string();
  *busy = r.find("\"busy\"") != std::string::npos;
  const size_t at = r.find("\"seq\":");
  *seq = at == std::string::npos ? 0 : std::strtoull(r.c_str() + at + 6, nullptr, 10);
  return true;
}

// Waits up to 100 ms for the next state on `sub`; its arrival time, or false if none came.
bool NextState(zmq::socket_t& sub, std::vector<zmq::message_t>* frames, Clock::time_point* at) {
  zmq::pollitem_t item{sub.handle(), 0, ZMQ_POLLIN, 0};
  if (zmq::poll(&item, 1, std::chrono::milliseconds(100)) == 0) return false;
  frames->clear();
  (void)zmq::recv_multipart(sub, std::back_inserter(*frames));
  *at = Clock::now();
  return true;
}

std::string Target(double x, double y, double z) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "{\"cmd\":\"set_target\",\"position\":[%.6f,%.6f,%.6f]}", x, y, z);
  return buf;
}

}  // namespace

int StreamBench(const std::string& scenario, double seconds, bool json) {
  if (!(seconds >= 1 && seconds <= 600)) {
    std::cerr << "tendril bench: --stream-seconds must be in 1..600\n";
    return kExitUsage;
  }
  Scenario sc;
  try {
    sc = LoadScenario(scenario);
  } catch (const ConfigError& e) {
    std::cerr << "tendril bench: " << e.what() << "\n";
    return kExitUsage;
  }
  WorkerOptions wo;
  PlannerWorker worker(sc, wo);
  InterfaceOptions io;
  io.port = 0;
  InterfaceServer server(&worker, io);
  std::string error;
  if (!server.Start(&error) || !worker.Start(&error)) {
    std::cerr << "tendril bench: " << error << "\n";
    return kExitFault;
  }
  // The client: a normal thread, but with 1 us timer slack, so that its 20 us polls of the
  // snapshot add no more than they say (devices/realtime.h).
  devices::TightenTimerSlack();
  zmq::context_t ctx;
  zmq::socket_t req(ctx, zmq::socket_type::req), sub(ctx, zmq::socket_type::sub);
  req.set(zmq::sockopt::linger, 0);
  sub.set(zmq::sockopt::linger, 0);
  sub.set(zmq::sockopt::subscribe, "state");
  req.connect("tcp://127.0.0.1:" + std::to_string(server.command_port()));
  sub.connect("tcp://127.0.0.1:" + std::to_string(server.state_port()));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // connections up
  const Vec3 tip = worker.Latest()->tip;

  // 1. Command to cycle: send, then the first snapshot that echoes the command's number.
  std::vector<double> latency;
  long long lost = 0;
  for (int i = 0; i < 500; ++i) {
    const double dx = (i % 2 == 0 ? 1 : -1) * 0.001;
    const Clock::time_point sent = Clock::now();
    uint64_t seq = 0;
    bool busy = false;
    if (!Request(req, Target(tip.x() + dx, tip.y(), tip.z()), &seq, &busy) || seq == 0) {
      ++lost;
      continue;
    }
    while (worker.Latest()->applied_command < seq && Ms(Clock::now() - sent) < 1000) {
      std::this_thread::sleep_for(std::chrono::microseconds(20));
    }
    latency.push_back(Ms(Clock::now() - sent));
    std::this_thread::sleep_until(sent + std::chrono::milliseconds(10));
  }
  // 2. Publication intervals as a subscriber receives them.
  std::vector<double> interval_error;
  {
    std::vector<zmq::message_t> frames;
    Clock::time_point now;
    // Drop what queued during part 1, to the first state that arrives on its own (at least 2 ms
    // after the one before it): states still in the socket's buffers arrive back to back and
    // would count as intervals of 0 ms.
    const Clock::time_point give_up = Clock::now() + std::chrono::seconds(2);
    for (Clock::time_point previous = Clock::now(); Clock::now() < give_up;) {
      if (!NextState(sub, &frames, &now)) continue;
      const bool live = Ms(now - previous) >= 2.0;
      previous = now;
      if (live) break;
    }
    const Clock::time_point end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(seconds));
    for (Clock::time_point last = Clock::now(); Clock::now() < end;) {
      if (!NextState(sub, &frames, &now)) continue;
      interval_error.push_back(std::abs(Ms(now - last) - 4.0));
      last = now;
    }
  }
  // 3. 1,000 requests per second, each waiting for its reply.
  long long sent_n = 0, replies = 0, busy_n = 0, stream_lost = 0;
  const Clock::time_point start = Clock::now();
  for (Clock::time_point next = start; Ms(Clock::now() - start) < seconds * 1000;
       next += std::chrono::milliseconds(1)) {
    std::this_thread::sleep_until(next);
    uint64_t seq = 0;
    bool busy = false;
    const double dx = 0.001 * static_cast<double>(sent_n % 2);
    ++sent_n;
    if (!Request(req, Target(tip.x() + dx, tip.y(), tip.z()), &seq, &busy)) {
      ++stream_lost;
      req = zmq::socket_t(ctx, zmq::socket_type::req);  // a REQ socket after a lost reply
      req.set(zmq::sockopt::linger, 0);
      req.connect("tcp://127.0.0.1:" + std::to_string(server.command_port()));
      continue;
    }
    ++replies;
    busy_n += busy ? 1 : 0;
  }
  const double rate = static_cast<double>(replies) / (Ms(Clock::now() - start) / 1000);
  const WorkerTiming timing = worker.Latest()->timing;
  server.Stop();
  worker.Stop();

  const Percentiles l = Of(latency), e = Of(interval_error);
  if (json) {
    std::printf(
        "{\"scenario\":\"%s\",\"command_to_cycle_ms\":{\"n\":%zu,\"p50\":%.4f,\"p99\":%.4f,"
        "\"max\":%.4f,\"lost\":%lld},\"publication_interval_error_ms\":{\"n\":%zu,\"p50\":%.4f,"
        "\"p99\":%.4f,\"max\":%.4f},\"stream\":{\"sent\":%lld,\"replies\":%lld,\"lost\":%lld,"
        "\"busy\":%lld,\"rate_hz\":%.1f},\"planner_period_error_p99_us\":%.1f}\n",
        sc.name.c_str(), l.n, l.p50, l.p99, l.max, lost, e.n, e.p50, e.p99, e.max, sent_n, replies,
        stream_lost, busy_n, rate, timing.period_error_p99_us);
  } else {
    std::printf("tendril bench --stream: %s, loopback, one process\n", sc.name.c_str());
    std::printf(
        "  command to cycle    p50 %7.3f ms  p99 %7.3f ms  max %7.3f ms  (%zu, %lld lost)\n", l.p50,
        l.p99, l.max, l.n, lost);
    std::printf(
        "  publication error   p50 %7.3f ms  p99 %7.3f ms  max %7.3f ms  (%zu intervals, "
        "250 Hz)\n",
        e.p50, e.p99, e.max, e.n);
    std::printf("  1,000 requests/s    %lld sent, %lld replies, %lld lost, %lld busy, %.1f/s\n",
                sent_n, replies, stream_lost, busy_n, rate);
    std::printf("  planner period error p99 %.1f us over the run\n", timing.period_error_p99_us);
  }
  return lost == 0 && stream_lost == 0 ? kExitOk : kExitFault;
}

}  // namespace tendril::app
