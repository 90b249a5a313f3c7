#pragma once
// A skill as a compiled sequence of phases: each phase keeps its own type (its controller, and
// so the size of its QP), and the tick reaches the current one through a fold over the indices,
// not through a virtual call.
#include <array>
#include <tuple>
#include <utility>

#include "tooluse/control/phase.hpp"

namespace tooluse::control {

template <int N, class... Phases>
class PhaseSequence {
 public:
  static constexpr int size = static_cast<int>(sizeof...(Phases));
  static_assert(size > 0, "a phase sequence needs at least one phase");

  explicit PhaseSequence(Phases... phases) : phases_(std::move(phases)...) {
    int k = 0;
    std::apply([&](const auto&... p) { ((log_[k++].name = p.name()), ...); }, phases_);
  }

  /// One tick: the current phase's command, or zero once the sequence has ended.
  RunnerStatus update(const PhaseInput<N>& in, PhaseOutput<N>& out) {
    if (status_ != RunnerStatus::running) {
      out.command.setZero(in.q.size());
      out.end = PhaseEnd::running;
      return status_;
    }
    PhaseEnd end = PhaseEnd::running;
    dispatch(std::make_index_sequence<sizeof...(Phases)>{}, [&](auto& phase) {
      if (!started_) {
        phase.start(in.time);
        log_[current_].start_time = in.time;
        started_ = true;
      }
      end = phase.update(in, out);
    });
    if (!log_[current_].record(out, end, in.time)) return status_;
    out.command.setZero(in.q.size());  // the next phase commands from the next tick on
    started_ = false;
    if (!reached_goal(end)) return status_ = RunnerStatus::failed;
    if (++current_ == size) status_ = RunnerStatus::finished;
    return status_;
  }

  RunnerStatus status() const { return status_; }
  int current_phase() const { return current_; }
  const std::array<PhaseLogEntry, sizeof...(Phases)>& log() const { return log_; }
  template <int I>
  auto& phase() {
    return std::get<I>(phases_);
  }

 private:
  template <std::size_t... I, class F>
  void dispatch(std::index_sequence<I...>, F&& f) {
    (void)((current_ == static_cast<int>(I) ? (f(std::get<I>(phases_)), true) : false) || ...);
  }

  std::tuple<Phases...> phases_;
  std::array<PhaseLogEntry, sizeof...(Phases)> log_{};
  int current_ = 0;
  bool started_ = false;
  RunnerStatus status_ = RunnerStatus::running;
};

}  // namespace tooluse::control
