#pragma once
// The definitions of pipeline.hpp's functions: included by it in header-only use, compiled once
// into `tooluse::compiled` otherwise.
#include <chrono>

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
  out.warnings = out.cloud.warnings;
  out.warnings.insert(out.warnings.end(), out.model.warnings.begin(), out.model.warnings.end());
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
