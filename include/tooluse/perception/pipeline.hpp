#pragma once
// From a raw cloud to features in one call: preprocess, segment, fit, extract. The stages are
// in preprocess.hpp, segment.hpp, tool.hpp and container.hpp; this header declares the two
// calls and their results only (see core/compiled.hpp).
#include "tooluse/core/compiled.hpp"
#include "tooluse/perception/types.hpp"

namespace tooluse::perception {

/// A tool's cloud to its parts, their superquadrics and its features for `task`.
TOOLUSE_INLINE ToolPerception perceive_tool(const Eigen::Ref<const Points3>& raw, Task task, const PerceptionOptions& options = {});

/// A container's cloud to its model: opening axis, rim, depth and (optionally) a superparaboloid.
TOOLUSE_INLINE ContainerPerception perceive_container(const Eigen::Ref<const Points3>& raw, const PerceptionOptions& options = {});

}  // namespace tooluse::perception

#ifndef TOOLUSE_COMPILED
#include "tooluse/perception/pipeline-inl.hpp"
#endif
