#pragma once
// Phases, their stop conditions, and the runner that sequences a skill's phases.
//
// Stop conditions follow the original system: two windows of the last `window` tool twists, the
// measured one (J q̇_measured) and the commanded one (J q̇_command); a window passes when it is
// full and every component of every sample is below `twist_threshold` in magnitude. The checks
// apply only once the phase's goal distance is within `activation_distance`. The phase ends when
// either window passes, or on contact where the phase asks for it. Beyond the original, a phase
// whose commanded window stays still for `stall_seconds` outside the activation distance ends as
// `stalled` (an unreachable goal), and one that runs past `timeout_seconds` ends as `timeout`,
// so that no phase can hang a skill. A phase that asks for it (`blocked_seconds` > 0) also ends,
// as reached, when within the activation distance its goal distance has come no
// `blocked_progress` closer for `blocked_seconds`: what the tool pushes against holds it there
// (a scoop's bowl turning in grains that jostle it, so neither window ever stays still).
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "tooluse/control/controller.hpp"
#include "tooluse/control/stop_conditions.hpp"

namespace tooluse::control {

enum class PhaseEnd : std::uint8_t {
  running,
  measured_still,   ///< the tool's measured twist stayed below the threshold: goal reached
  commanded_still,  ///< the commanded twist stayed below the threshold: goal reached
  contact,          ///< the tool touched something and the phase stops on contact
  stalled,          ///< the command went still far from the goal: the goal is out of reach
  blocked,          ///< near the goal, held where it is by what it pushes against (when asked for)
  timeout,
  failed,           ///< the controller found no command
};

inline const char* to_string(PhaseEnd e) {
  switch (e) {
    case PhaseEnd::running: return "running";
    case PhaseEnd::measured_still: return "measured velocity near zero";
    case PhaseEnd::commanded_still: return "commanded velocity near zero";
    case PhaseEnd::contact: return "contact";
    case PhaseEnd::stalled: return "stalled away from the goal";
    case PhaseEnd::blocked: return "held short of the goal by what it pushes against";
    case PhaseEnd::timeout: return "timeout";
    case PhaseEnd::failed: return "controller failed";
  }
  return "unknown";
}
inline bool reached_goal(PhaseEnd e) {
  return e == PhaseEnd::measured_still || e == PhaseEnd::commanded_still || e == PhaseEnd::contact || e == PhaseEnd::blocked;
}

/// The last `size` twists, without allocation.
class TwistWindow {
 public:
  static constexpr int capacity = 64;
  explicit TwistWindow(int size = 10) : size_(std::clamp(size, 1, capacity)) {}
  void clear() { count_ = next_ = 0; }
  void push(const Eigen::Matrix<double, 6, 1>& twist) {
    samples_[next_] = twist.cwiseAbs().maxCoeff();
    next_ = (next_ + 1) % size_;
    count_ = std::min(count_ + 1, size_);
  }
  bool full() const { return count_ == size_; }
  /// Full, and every component of every sample below the threshold (NaN never passes).
  bool passes(double threshold) const {
    if (!full()) return false;
    for (int i = 0; i < size_; ++i)
      if (!(samples_[i] < threshold)) return false;
    return true;
  }

 private:
  int size_;
  int count_ = 0, next_ = 0;
  std::array<double, capacity> samples_{};
};

template <int N>
struct PhaseInput {
  using VectorN = Eigen::Matrix<double, N, 1, 0, expr::max_dof<N>, 1>;
  VectorN q;
  VectorN q_dot_measured;
  bool contact = false;
  double time = 0;  ///< seconds, any monotonic clock
};

template <int N>
struct PhaseOutput {
  using VectorN = Eigen::Matrix<double, N, 1, 0, expr::max_dof<N>, 1>;
  VectorN command;
  PhaseEnd end = PhaseEnd::running;
  double goal_distance = 0;
  ControllerStatus controller_status = ControllerStatus::ok;
  double compute_seconds = 0;
};

/// What the runner needs of a phase; the phases themselves are compiled types.
template <int N>
class PhaseInterface {
 public:
  virtual ~PhaseInterface() = default;
  virtual const std::string& name() const = 0;
  virtual void start(double time) = 0;
  virtual PhaseEnd update(const PhaseInput<N>& in, PhaseOutput<N>& out) = 0;
};

/// A phase: a controller, the distance to its goal, the tool frame whose twist the stop
/// conditions watch, and the stop conditions.
template <int N, class ControllerType, expr::ScalarExpression Distance>
class Phase final : public PhaseInterface<N> {
 public:
  Phase(std::string name, ControllerType controller, Distance goal_distance, expr::LinkFrame tool_frame,
        StopConditions stop = {})
      : name_(std::move(name)),
        controller_(std::move(controller)),
        distance_(std::move(goal_distance)),
        tool_frame_(std::move(tool_frame)),
        stop_(stop),
        measured_(stop.window),
        commanded_(stop.window) {
    expr::check(distance_, controller_.chain(), controller_.workspace().parameters());
    expr::check(tool_frame_, controller_.chain(), nullptr);
    if (!(stop_.twist_threshold > 0)) throw Error("phase '" + name_ + "': twist threshold must be positive");
    if (stop_.window < 1 || stop_.window > TwistWindow::capacity)
      throw Error("phase '" + name_ + "': stop window must hold 1 to " + std::to_string(TwistWindow::capacity) + " samples");
    if (!(stop_.blocked_seconds >= 0) || !std::isfinite(stop_.blocked_seconds) || (stop_.blocked_seconds > 0 && !(stop_.blocked_progress > 0)))
      throw Error("phase '" + name_ + "': the blocked stop needs a time of at least 0 s and a positive progress");
  }

  const std::string& name() const override { return name_; }
  ControllerType& controller() { return controller_; }

  void start(double time) override {
    start_time_ = time;
    still_since_ = -1;
    closest_ = std::numeric_limits<double>::infinity();
    closer_since_ = time;
    measured_.clear();
    commanded_.clear();
  }

  PhaseEnd update(const PhaseInput<N>& in, PhaseOutput<N>& out) override {
    controller_input_.q = in.q;
    out.controller_status = controller_.update(controller_input_, controller_output_);
    out.command = controller_output_.command;
    out.compute_seconds = controller_output_.compute_seconds;
    out.end = PhaseEnd::running;
    if (out.controller_status == ControllerStatus::failed || out.controller_status == ControllerStatus::bad_input) {
      out.command.setZero(in.q.size());
      return out.end = PhaseEnd::failed;
    }
    const auto& ws = controller_.workspace();  // updated at in.q by the controller
    out.goal_distance = expr::evaluate(distance_, ws).value[0];
    const auto frame = expr::evaluate(tool_frame_, ws);
    measured_.push(frame.J_twist_q * in.q_dot_measured);
    commanded_.push(frame.J_twist_q * out.command);
    if (stop_.on_contact && in.contact) return out.end = PhaseEnd::contact;
    if (out.goal_distance <= stop_.activation_distance) {
      if (measured_.passes(stop_.twist_threshold)) return out.end = PhaseEnd::measured_still;
      if (commanded_.passes(stop_.twist_threshold)) return out.end = PhaseEnd::commanded_still;
      still_since_ = -1;
      if (stop_.blocked_seconds > 0 && std::isfinite(out.goal_distance)) {
        if (out.goal_distance < closest_ - stop_.blocked_progress) {
          closest_ = out.goal_distance;
          closer_since_ = in.time;
        } else if (in.time - closer_since_ >= stop_.blocked_seconds) {
          return out.end = PhaseEnd::blocked;
        }
      }
    } else if (commanded_.passes(stop_.twist_threshold)) {
      if (still_since_ < 0) still_since_ = in.time;
      if (in.time - still_since_ >= stop_.stall_seconds) return out.end = PhaseEnd::stalled;
    } else {
      still_since_ = -1;
    }
    if (in.time - start_time_ > stop_.timeout_seconds) return out.end = PhaseEnd::timeout;
    return out.end;
  }

 private:
  std::string name_;
  ControllerType controller_;
  Distance distance_;
  expr::LinkFrame tool_frame_;
  StopConditions stop_;
  TwistWindow measured_, commanded_;
  typename ControllerType::Input controller_input_;
  typename ControllerType::Output controller_output_;
  double start_time_ = 0;
  double still_since_ = -1;
  double closest_ = std::numeric_limits<double>::infinity(), closer_since_ = 0;
};

template <int N, class ControllerType, class Distance>
auto make_phase(std::string name, ControllerType controller, Distance goal_distance, expr::LinkFrame tool_frame,
                StopConditions stop = {}) {
  return std::make_unique<Phase<N, ControllerType, Distance>>(std::move(name), std::move(controller),
                                                              std::move(goal_distance), std::move(tool_frame), stop);
}

struct PhaseLogEntry {
  std::string name;
  double start_time = 0;
  double end_time = 0;
  PhaseEnd end = PhaseEnd::running;
  double final_goal_distance = 0;
  int ticks = 0;
  int relaxed_ticks = 0;
  double max_compute_seconds = 0;

  /// Books one tick of the phase; true when the phase ended on it.
  template <class Output>
  bool record(const Output& out, PhaseEnd tick_end, double time) {
    ++ticks;
    relaxed_ticks += out.controller_status == ControllerStatus::relaxed;
    max_compute_seconds = std::max(max_compute_seconds, out.compute_seconds);
    final_goal_distance = out.goal_distance;
    if (tick_end == PhaseEnd::running) return false;
    end = tick_end;
    end_time = time;
    return true;
  }
};

enum class RunnerStatus : std::uint8_t { running, finished, failed };

/// Runs a skill's phases one after another. The command is zero once the skill has ended.
template <int N>
class PhaseRunner {
 public:
  struct Options {
    bool stop_on_failure = true;  ///< a phase that stalls, times out or fails ends the skill
  };

  explicit PhaseRunner(Options options = {}) : options_(options) {}
  void add(std::unique_ptr<PhaseInterface<N>> phase) {
    if (!phase) throw Error("PhaseRunner::add given no phase");
    log_.push_back({phase->name()});  // entries exist up front: the loop never allocates
    phases_.push_back(std::move(phase));
  }

  RunnerStatus update(const PhaseInput<N>& in, PhaseOutput<N>& out) {
    if (status_ != RunnerStatus::running || phases_.empty()) {
      out.command.setZero(in.q.size());
      out.end = PhaseEnd::running;
      if (phases_.empty()) status_ = RunnerStatus::finished;
      return status_;
    }
    if (!started_) {
      phases_[current_]->start(in.time);
      log_[current_].start_time = in.time;
      started_ = true;
    }
    const PhaseEnd end = phases_[current_]->update(in, out);
    if (!log_[current_].record(out, end, in.time)) return status_;
    out.command.setZero(in.q.size());  // the next phase commands from the next tick on
    started_ = false;
    if (!reached_goal(end) && options_.stop_on_failure) return status_ = RunnerStatus::failed;
    if (++current_ == static_cast<int>(phases_.size())) status_ = RunnerStatus::finished;
    return status_;
  }

  RunnerStatus status() const { return status_; }
  int current_phase() const { return current_; }
  int phase_count() const { return static_cast<int>(phases_.size()); }
  /// One entry per phase; phases not yet started have no ticks and end `running`.
  const std::vector<PhaseLogEntry>& log() const { return log_; }

 private:
  Options options_;
  std::vector<std::unique_ptr<PhaseInterface<N>>> phases_;
  std::vector<PhaseLogEntry> log_;
  int current_ = 0;
  bool started_ = false;
  RunnerStatus status_ = RunnerStatus::running;
};

}  // namespace tooluse::control
