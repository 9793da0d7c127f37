#include "brake_monitor_node.hpp"

#include <chrono>
#include <cstdio>
#include <thread>

#include "dds/stamp.hpp"

namespace focusdepth {
namespace {

constexpr const char* kService = "brake_monitor";

msg::BrakeState to_msg(BrakeState s) {
  switch (s) {
    case BrakeState::clear: return msg::CLEAR;
    case BrakeState::warn: return msg::WARN;
    case BrakeState::brake: return msg::BRAKE;
    case BrakeState::fault: return msg::FAULT;
  }
  return msg::FAULT;
}

// The sample as the core sees it; throws InputError when its sequences do not match its size.
DepthMapInput to_input(const msg::DepthMap& m) {
  DepthMapInput in;
  in.sweep_id = m.sweep_id();
  const std::uint64_t cells = static_cast<std::uint64_t>(m.width()) * m.height();
  if (m.depth().size() != cells || (!m.confidence().empty() && m.confidence().size() != cells)) {
    throw InputError("sweep " + std::to_string(m.sweep_id()) + ": DepthMap of " + std::to_string(m.width()) + "x" +
                     std::to_string(m.height()) + " carries " + std::to_string(m.depth().size()) + " depths and " +
                     std::to_string(m.confidence().size()) + " confidences");
  }
  if (cells > 0) {
    // Views into the sample: the core reads them before the callback returns.
    in.depth = cv::Mat(static_cast<int>(m.height()), static_cast<int>(m.width()), CV_32F,
                       const_cast<float*>(m.depth().data()));
    if (!m.confidence().empty()) {
      in.confidence = cv::Mat(static_cast<int>(m.height()), static_cast<int>(m.width()), CV_32F,
                              const_cast<float*>(m.confidence().data()));
    }
  }
  in.metric = m.metric();
  in.complete = m.complete();
  in.frames_used = static_cast<int>(m.frames_used());
  in.frames_expected = static_cast<int>(m.frames_expected());
  in.coverage = m.coverage();
  in.latency_s = m.latency_s();
  in.missing_planes.assign(m.missing_planes().begin(), m.missing_planes().end());
  return in;
}

}  // namespace

BrakeMonitorNode::BrakeMonitorNode(const DdsSettings& dds, const BrakeMonitorConfig& config)
    : config_(config),
      participant_(dds, kService),
      decision_writer_(participant_.make_writer<msg::BrakeDecision>()),
      health_(participant_, kService, 0, std::chrono::milliseconds(static_cast<int>(config.health_period_s * 1000))),
      core_(config, BrakeMonitorCore::Clock::now()) {
  vehicle_reader_ =
      participant_.make_reader<msg::VehicleState>([this](const msg::VehicleState& v) { on_vehicle_state(v); });
  map_reader_ = participant_.make_reader<msg::DepthMap>([this](const msg::DepthMap& m) { on_depth_map(m); });
  health_.set_state(msg::HEALTH_OK);
  std::lock_guard lock(mutex_);
  publish(core_.last_verdict(), 0, std::string("FAULT  (") + core_.last_verdict().reason + ")");
}

BrakeMonitorNode::~BrakeMonitorNode() {
  map_reader_.reset();
  vehicle_reader_.reset();
}

void BrakeMonitorNode::on_vehicle_state(const msg::VehicleState& state) {
  std::lock_guard lock(mutex_);
  core_.on_vehicle_state(state.speed_mps(), BrakeMonitorCore::Clock::now());
}

void BrakeMonitorNode::on_depth_map(const msg::DepthMap& map) {
  std::lock_guard lock(mutex_);
  health_.count_received();
  DepthMapInput in;
  BrakeVerdict verdict;
  try {
    in = to_input(map);
    verdict = core_.on_depth_map(in, BrakeMonitorCore::Clock::now());
  } catch (const InputError& e) {
    health_.error(e.what());
    verdict = fault_verdict(e.what());
  }
  last_sweep_ = map.sweep_id();
  publish(verdict, map.sweep_id(), describe_decision(in, verdict));
}

void BrakeMonitorNode::publish(const BrakeVerdict& v, std::uint32_t sweep_id, const std::string& line) {
  msg::BrakeDecision d;
  d.stamp_ns(stamp_now_ns());
  d.sweep_id(sweep_id);
  d.state(to_msg(v.state));
  d.reason(v.reason.substr(0, 160));
  d.distance_m(v.distance_m);
  d.ttc_s(v.ttc_s);
  if (decision_writer_->publish(d)) {
    health_.count_published();
  } else {
    health_.error("BrakeDecision not accepted by DDS");
  }
  if (config_.print_decisions) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }
}

void BrakeMonitorNode::spin(const volatile std::sig_atomic_t& stop) {
  using Clock = BrakeMonitorCore::Clock;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.check_period_s));
  Clock::time_point next = Clock::now();
  while (stop == 0) {
    {
      std::lock_guard lock(mutex_);
      if (const auto fault = core_.on_timer(Clock::now())) {
        publish(*fault, last_sweep_, std::string("after sweep ") + std::to_string(last_sweep_) + "  FAULT  (" +
                                         fault->reason + ")");
      }
    }
    next += period;
    std::this_thread::sleep_until(next);
  }
}

}  // namespace focusdepth
