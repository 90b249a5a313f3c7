#pragma once
// When a phase ends (control/phase.hpp reads them): a plain settings type, so that the option
// structs that hold stop conditions need nothing of the controller.
namespace tooluse::control {

struct StopConditions {
  double twist_threshold = 0.002;   ///< per twist component (m/s, rad/s)
  double activation_distance = 0.15;
  bool on_contact = false;
  int window = 10;                  ///< samples, at most TwistWindow::capacity (64)
  double stall_seconds = 2.0;
  double timeout_seconds = 60.0;
  double blocked_seconds = 0;       ///< > 0: end, reached, after this long no closer near the goal
  double blocked_progress = 0.002;  ///< m closer that counts as progress
};

}  // namespace tooluse::control
