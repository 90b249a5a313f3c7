#pragma once
// Episode recording: joint trajectory, tool pose and material state at a fixed rate, kept in
// memory and written as CSV (one row per frame) for plotting and comparison between runs.
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <string>
#include <vector>

#include "tooluse/core/error.hpp"

namespace tooluse::sim {

struct Frame {
  double time = 0;
  Eigen::VectorXd q;
  Eigen::Isometry3d world_T_tool = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> material;  ///< positions of the material's bodies
  bool operator==(const Frame& o) const {
    return time == o.time && q == o.q && world_T_tool.matrix() == o.world_T_tool.matrix() && material == o.material;
  }
};

class Recorder {
 public:
  explicit Recorder(double rate_hz = 50.0) : period_(1.0 / rate_hz) {
    if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw Error("recording rate must be positive");
  }
  /// Records a frame if at least one period has passed since the last one (the first call always).
  bool offer(double time, const Eigen::VectorXd& q, const Eigen::Isometry3d& world_T_tool,
             const std::vector<Eigen::Vector3d>& material = {}) {
    if (!frames_.empty() && time < next_time_ - 1e-12) return false;
    frames_.push_back({time, q, world_T_tool, material});
    next_time_ = (frames_.size() == 1 ? time : next_time_) + period_;
    return true;
  }
  const std::vector<Frame>& frames() const { return frames_; }

  /// time, q_0..q_{n-1}, tool x y z qw qx qy qz, then x y z of each material body.
  void write_csv(const std::string& path) const {
    std::ofstream out(path);
    if (!out) throw Error("cannot write recording '" + path + "'");
    out << std::setprecision(17);
    for (const Frame& f : frames_) {
      out << f.time;
      for (int i = 0; i < f.q.size(); ++i) out << ',' << f.q[i];
      const Eigen::Quaterniond r(f.world_T_tool.linear());
      const Eigen::Vector3d p = f.world_T_tool.translation();
      out << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << r.w() << ',' << r.x() << ',' << r.y() << ',' << r.z();
      for (const auto& m : f.material) out << ',' << m.x() << ',' << m.y() << ',' << m.z();
      out << '\n';
    }
  }

 private:
  double period_;
  double next_time_ = 0;
  std::vector<Frame> frames_;
};

}  // namespace tooluse::sim
