// 03: the features of a tool it has never seen.
// A procedural spatula is scanned by the simulated depth camera; perception splits it into parts,
// fits a superquadric to each, decides which part scrapes and which is the handle, and returns
// the grasp, the tip and the orientation to hold it in. The cloud carries no labels.
#include <cstdio>

#include "tooluse/geometry/kitchen.hpp"
#include "tooluse/geometry/scanner.hpp"
#include "tooluse/io/features_picture.hpp"
#include "tooluse/perception/pipeline.hpp"

int main() {
  const tooluse::ProceduralTool spatula = tooluse::kitchen_tool("spatula_angled");
  const tooluse::TriangleMesh mesh = spatula.object.mesh();
  // One view from 50 cm, above and to the side.
  const Eigen::Vector3d centre(0.13, 0, 0), eye = centre + 0.5 * Eigen::Vector3d(0.3, -0.4, 1.0).normalized();
  const tooluse::Scan scan = tooluse::scan_mesh(mesh, tooluse::look_at(eye, centre), tooluse::DepthCamera{}, 1);

  const auto r = tooluse::perception::perceive_tool(scan.points, tooluse::Task::scrape);
  const auto& f = r.features;
  std::printf("%ld scanned points -> %zu parts by %s in %.1f ms\n", static_cast<long>(scan.points.cols()), r.model.parts.size(),
              r.segmentation.method.c_str(), r.time_ms);
  std::printf("scrape with part %d, hold part %d (%s)\n", f.action_part, f.handle_part, f.usable ? "usable" : f.reason.c_str());
  auto show = [](const char* name, const Eigen::Vector3d& found, const Eigen::Vector3d& truth) {
    std::printf("  %-13s %7.4f %7.4f %7.4f   truth %7.4f %7.4f %7.4f   error %.1f mm\n", name, found.x(), found.y(), found.z(),
                truth.x(), truth.y(), truth.z(), 1000 * (found - truth).norm());
  };
  show("grasp_point", f.grasp_point.value, spatula.truth.grasp_point);
  show("tip", f.tip.value, spatula.truth.tip);
  show("heel", f.heel.value, spatula.truth.heel);
  show("action_centre", f.action_centre.value, spatula.truth.action_centre);
  tooluse::perception::draw_tool_features("03_tool_features.png", r.model, f);
  std::printf("picture: 03_tool_features.png\n");
  return 0;
}
