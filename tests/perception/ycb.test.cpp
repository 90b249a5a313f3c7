// Perception on the YCB scans (../shared/assets): features are computed and agree with values
// measured by hand from the meshes (vertex extremes, the rim band's circle, the inner bottom's
// height). Registered only when the assets folder exists.
#include "tooluse/perception/container_queries.hpp"
#include "tooluse/perception/pipeline.hpp"

#undef CHECK  // glog's, defined through Ceres; these tests use Catch's
#include <catch2/catch.hpp>
#include <filesystem>
#include <numbers>

#include "tooluse/geometry/mesh_io.hpp"
#include "tooluse/geometry/scanner.hpp"

namespace p = tooluse::perception;
using Eigen::Vector3d;
using tooluse::Task;

namespace {
tooluse::TriangleMesh ycb(const std::string& name) {
  return tooluse::load_mesh(std::filesystem::path(TOOLUSE_ASSETS_DIR) / "objects" / "ycb" / name / "google_16k" / "textured.obj");
}
tooluse::Points3 scan(const tooluse::TriangleMesh& mesh, const Vector3d& direction, double distance) {
  const Vector3d centre = 0.5 * (mesh.vertices.rowwise().maxCoeff() + mesh.vertices.rowwise().minCoeff());
  return tooluse::scan_mesh(mesh, tooluse::look_at(centre + distance * direction.normalized(), centre), tooluse::DepthCamera{}, 2).points;
}
double degrees(const Vector3d& a, const Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / std::numbers::pi; }

struct Measured {  // by hand from the mesh: the top band's circle and the inner bottom under it
  const char* name;
  Vector3d rim_centre;
  double rim_radius, depth;
};
}  // namespace

TEST_CASE("YCB containers: rim, aperture centre and depth as measured on the mesh", "[perception][ycb]") {
  for (const Measured& m : {Measured{"024_bowl", {-0.0149, -0.0433, 0.0545}, 0.078, 0.052},
                            Measured{"025_mug", {-0.0206, 0.0172, 0.0808}, 0.0439, 0.0777},
                            Measured{"029_plate", {-0.0113, 0.0006, 0.0236}, 0.1266, 0.0229}}) {
    const auto mesh = ycb(m.name);
    for (const bool scanned : {false, true}) {
      INFO(m.name << (scanned ? " scanned" : " complete"));
      const auto cloud = scanned ? scan(mesh, Vector3d(-0.64, 0, 0.77), 0.7) : tooluse::sample_surface(mesh, 10000, 1);
      const auto r = p::perceive_container(cloud);
      CHECK(degrees(r.model.rim.normal, Vector3d::UnitZ()) < 3.0);
      CHECK((r.model.rim.centre - m.rim_centre).norm() < (scanned ? 0.008 : 0.004));
      CHECK(std::abs(r.model.rim.radius() - m.rim_radius) < (scanned ? 0.006 : 0.004));
      const bool bound = r.model.depth_confidence < 0.2;  // a hidden bottom is reported as a lower bound
      if (bound) CHECK(r.model.depth < 1.01 * m.depth);
      else CHECK(r.model.depth == Approx(m.depth).epsilon(0.08));
      const Vector3d query = m.rim_centre + Vector3d(0.4, 0.1, 0.0);
      const Vector3d edge = p::edge_point(r.model, query);
      const Vector3d expected = m.rim_centre + m.rim_radius * Vector3d(0.4, 0.1, 0.0).normalized();
      CHECK((edge - expected).norm() < (scanned ? 0.010 : 0.006));
    }
  }
}

TEST_CASE("YCB tools: the head, tip and grasp fall where the mesh has them", "[perception][ycb]") {
  struct Tool {
    const char* name;
    Task task;
    Vector3d head_end, handle_end;  // extreme vertices along the length, measured on the mesh
    bool usable;
  };
  for (const Tool& t : {Tool{"033_spatula", Task::scrape, {0.1196, -0.1282, 0.0012}, {-0.1797, -0.0428, 0.0175}, true},
                        Tool{"032_knife", Task::cut, {-0.1268, -0.0303, 0.0011}, {0.088, -0.0278, 0.0082}, true},
                        Tool{"031_spoon", Task::scoop, {-0.119, 0.0257, 0.0005}, {0.0651, -0.0409, 0.0058}, true},
                        Tool{"030_fork", Task::scrape, {-0.1242, -0.0324, 0.0016}, {0.0734, -0.021, 0.0084}, true}}) {
    const auto mesh = ycb(t.name);
    INFO(t.name);
    const auto r = p::perceive_tool(tooluse::sample_surface(mesh, 8000, 1), t.task);
    const auto& f = r.features;
    const Vector3d length = (t.head_end - t.handle_end).normalized();
    CHECK(r.model.parts.size() >= 2);
    CHECK(f.major_axis.value.dot(length) > std::cos(10 * std::numbers::pi / 180));
    // The tip is the head's far end (within the head's width of the extreme vertex), the grasp is
    // on the handle's half.
    CHECK((f.tip.value - t.head_end).norm() < 0.025);
    CHECK((f.grasp_point.value - t.handle_end).dot(length) < 0.5 * (t.head_end - t.handle_end).norm());
    if (t.usable) CHECK(f.usable);
    // The YCB spoon lies face down: its hollow (3.5 mm deep on the mesh) opens towards -z.
    if (t.task == Task::scoop) CHECK(degrees(f.scoop_up.value, -Vector3d::UnitZ()) < 35.0);
    if (t.task == Task::cut) CHECK(std::abs(f.blade_direction.value.dot(length)) > 0.95);
  }
}

TEST_CASE("YCB tools: the fork's four tines are counted on its scan, the other tools end solid", "[perception][ycb][scan]") {
  const tooluse::ScanPlan plan;
  for (const auto& [name, teeth] : {std::pair{"030_fork", 4}, {"031_spoon", 1}, {"032_knife", 1}, {"033_spatula", 1}}) {
    INFO(name);
    const auto r = p::perceive_tool(plan.scan_tool(ycb(name), 0), Task::cut);
    CHECK(r.model.end_teeth == teeth);
  }
}
