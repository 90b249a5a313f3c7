#pragma once
// How well an episode's tool perception recovers a tool whose truth is known: the tool scanned
// from around as the episode scans it (same mesh, camera and seed), perceived for every task, and
// compared with the generator's parts, grasp, tip and fitness. `tooluse eval-perception --tools`
// runs it over the generated corpus.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "tooluse/core/task.hpp"
#include "tooluse/episode/scene.hpp"
#include "tooluse/geometry/kitchen.hpp"
#include "tooluse/geometry/mesh.hpp"
#include "tooluse/perception/pipeline.hpp"
#include "tooluse/perception/point_index.hpp"
#include "tooluse/perception/rand_index.hpp"
#include "tooluse/perception/tool.hpp"

namespace tooluse::episode {

/// One task's outcome on one scan.
struct ToolTaskCheck {
  Task task = Task::scrape;
  bool fit = false;        ///< the truth says the tool serves the task
  bool usable = false;     ///< perception found a part usable for it
  double score = 0;        ///< the acting part's task score
  std::string reason;      ///< perception's, when not usable
  bool head_found = false; ///< the acting part is mostly the truth's head
  double grasp_error = 0, tip_error = 0;  ///< m, against the truth
  bool right() const { return fit == usable; }
};

struct ToolPerceptionCheck {
  std::string tool;
  std::uint64_t seed = 0;
  bool perceived = false;  ///< perception gave a model; `error` says why not
  std::string error;
  int parts = 0;              ///< found
  double rand_index = 0;      ///< adjusted, of the found parts against the truth's
  std::string segmentation;   ///< the method that won
  std::array<ToolTaskCheck, 3> tasks{};  ///< in kAllTasks order
};

namespace detail {
/// The truth's part of every point: that of the nearest point of a dense sample of each part's
/// clean surface.
inline std::vector<int> truth_labels(const LabelledObject& object, const Points3& points, double spacing) {
  std::vector<Points3> samples;
  std::vector<int> sample_part;
  for (std::size_t k = 0; k < object.parts.size(); ++k) {
    const auto count = static_cast<Eigen::Index>(object.parts[k].mesh.area() / (spacing * spacing)) + 100;
    samples.push_back(sample_surface(object.parts[k].mesh, count, 7 + k));
    sample_part.insert(sample_part.end(), static_cast<std::size_t>(count), static_cast<int>(k));
  }
  const Points3 all = concatenate(samples);
  const perception::PointIndex index(all);
  std::vector<int> out(static_cast<std::size_t>(points.cols()));
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    Eigen::Index nearest = 0;
    double squared = 0;
    index.nearest(points.col(i), 1, &nearest, &squared);
    out[static_cast<std::size_t>(i)] = sample_part[static_cast<std::size_t>(nearest)];
  }
  return out;
}
}  // namespace detail

/// `tool` scanned as an episode with `options` scans it (`seen_mesh`, `options.seed`), perceived
/// with the episode's options for every task, and compared with `truth` (the tool's frame, which
/// is the scan's). Perception's refusals come back as `perceived = false`, never as an exception.
inline ToolPerceptionCheck check_tool_perception(const EpisodeObject& tool, const ProceduralTool& truth, const EpisodeOptions& options) {
  ToolPerceptionCheck check;
  check.tool = tool.name;
  check.seed = options.seed;
  const Points3 cloud = tool.cloud ? *tool.cloud : options.scan.scan_tool(tool.seen_mesh(), options.seed);
  try {
    // Perceived once; the features of the other tasks come from the same model.
    const perception::ToolPerception seen = perception::perceive_tool(cloud, kAllTasks[0], options.perception);
    const perception::ToolModel& model = seen.model;
    const std::vector<int> truth_of = detail::truth_labels(truth.object, model.points, 0.5 * model.voxel_size);
    check.perceived = true;
    check.parts = static_cast<int>(model.parts.size());
    check.segmentation = seen.segmentation.method;
    check.rand_index = perception::adjusted_rand_index(truth_of, model.labels);
    for (std::size_t t = 0; t < kAllTasks.size(); ++t) {
      ToolTaskCheck& c = check.tasks[t];
      c.task = kAllTasks[t];
      c.fit = truth.truth.suits(c.task);
      perception::ToolFeatures f = perception::tool_features(model, c.task, options.perception.tool_features);
      // refused on the shared model: perceived for this task alone, as an episode does, which
      // may take a segmentation as good as the chosen one
      std::optional<perception::ToolPerception> alone;
      if (!f.usable) {
        alone = perception::perceive_tool(cloud, c.task, options.perception);
        if (alone->features.usable) f = alone->features;
      }
      const perception::ToolModel& used = alone && alone->features.usable ? alone->model : model;
      c.usable = f.usable;
      c.score = f.task_score;
      c.reason = f.reason;
      if (f.action_part < 0) continue;
      int head = 0;
      const auto& acting = used.parts[static_cast<std::size_t>(f.action_part)].points;
      for (int i : acting) head += truth_of[static_cast<std::size_t>(i)] == truth.truth.head_part;
      c.head_found = 2 * head > static_cast<int>(acting.size());
      c.grasp_error = (f.grasp_point.value - truth.truth.grasp_point).norm();
      c.tip_error = (f.tip.value - truth.truth.tip).norm();
    }
  } catch (const Error& e) {
    check.error = e.what();
  }
  return check;
}

}  // namespace tooluse::episode
