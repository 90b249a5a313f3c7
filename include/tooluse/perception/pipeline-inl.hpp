#pragma once
// The definitions of pipeline.hpp's functions: included by it in header-only use, compiled once
// into `tooluse::compiled` otherwise.
#include <chrono>
#include <string>

#include "tooluse/perception/container.hpp"
#include "tooluse/perception/pipeline.hpp"
#include "tooluse/perception/preprocess.hpp"
#include "tooluse/perception/segment.hpp"
#include "tooluse/perception/tool.hpp"

namespace tooluse::perception {

TOOLUSE_INLINE ToolPerception perceive_tool(const Eigen::Ref<const Points3>& raw, Task task, const PerceptionOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  ToolPerception out;
  out.cloud = preprocess(raw, options.preprocess);
  out.segmentation = segment_parts(out.cloud, options.segment);
  out.model = build_tool_model(out.cloud.points, out.segmentation.labels, out.cloud.voxel_size, options.tool_model);
  out.model.segmentation = out.segmentation.method;
  count_end_teeth(out.model, raw);
  out.features = tool_features(out.model, task, options.tool_features);
  std::string alternative;
  if (!out.features.usable && out.segmentation.parts == 1) {
    // one part has no handle to hold: a split into parts as good as it, with a part fit for the
    // task, is taken instead. On gen:all:0-33 (3 seeds) that perceives the 4 refused cleavers
    // fit to cut and 2 knives fit to scoop; taken from two parts as well, 425 more of the 1 632
    // unfit tool-task pairs looked fit.
    for (Segmentation& other : equally_good_segmentations(out.cloud, out.segmentation, options.segment)) {
      if (other.parts < 2) continue;
      ToolModel model = build_tool_model(out.cloud.points, other.labels, out.cloud.voxel_size, options.tool_model);
      model.segmentation = other.method;
      count_end_teeth(model, raw);
      ToolFeatures features = tool_features(model, task, options.tool_features);
      if (!features.usable) continue;
      alternative = "the best segmentation (" + out.segmentation.method + ", " + std::to_string(out.segmentation.parts) + " parts) gave: " +
                    out.features.reason + "; one as good (" + other.method + ", " + std::to_string(other.parts) +
                    " parts, within the price of a part) has a part fit for the task and is used";
      other.candidates = std::move(out.segmentation.candidates);
      out.segmentation = std::move(other);
      out.model = std::move(model);
      out.features = std::move(features);
      break;
    }
  }
  out.warnings = out.cloud.warnings;
  out.warnings.insert(out.warnings.end(), out.model.warnings.begin(), out.model.warnings.end());
  if (!alternative.empty()) out.warnings.push_back(alternative);
  if (!out.features.usable) out.warnings.push_back(out.features.reason);
  out.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return out;
}

TOOLUSE_INLINE ContainerPerception perceive_container(const Eigen::Ref<const Points3>& raw, const PerceptionOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  ContainerPerception out;
  out.cloud = preprocess(raw, options.container_preprocess);
  out.model = build_container_model(out.cloud.points, out.cloud.voxel_size, options.container);
  out.warnings = out.cloud.warnings;
  out.warnings.insert(out.warnings.end(), out.model.warnings.begin(), out.model.warnings.end());
  out.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return out;
}

}  // namespace tooluse::perception
