// Tool perception against the procedural kitchen's ground truth: segmentation (adjusted Rand
// index against the generator's part labels), the acting part per task, and the feature errors on
// complete clouds and single-view scans; invariance to rigid motions; determinism.
#include "tooluse/perception/pipeline.hpp"
#include "tooluse/perception/preprocess.hpp"
#include "tooluse/perception/segment.hpp"
#include "tooluse/perception/tool.hpp"

#undef CHECK  // glog's, defined through Ceres; these tests use Catch's
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "perception_support.hpp"
#include "tooluse/geometry/corpus.hpp"
#include "tooluse/perception/rand_index.hpp"

namespace p = tooluse::perception;
using tooluse::Task;
using Eigen::Vector3d;

namespace {

struct Errors {
  double ari = 0, grasp = 0, tip = 0, heel = 0, centre = 0, direction_deg = 0;
  bool action_ok = false;
};

double degrees_between(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

/// The task a tool is made for: its truth's first of cut, scoop, scrape.
Task primary_task(const tooluse::ToolTruth& t) { return t.cut ? Task::cut : t.scoop ? Task::scoop : Task::scrape; }

Errors measure(const tooluse::ProceduralTool& tool, const test_support::LabelledCloud& cloud, Task task,
               const Eigen::Isometry3d& world_T_tool = Eigen::Isometry3d::Identity()) {
  const p::ToolPerception r = p::perceive_tool(cloud.points, task);
  const auto& f = r.features;
  const auto truth_labels = test_support::transfer_labels(cloud, r.cloud.points);
  Errors e;
  e.ari = p::adjusted_rand_index(truth_labels, r.model.labels);
  // The acting part is right when most of its points carry the truth's head label.
  int head = 0;
  for (int i : r.model.parts[static_cast<std::size_t>(f.action_part)].points) head += truth_labels[static_cast<std::size_t>(i)] == tool.truth.head_part;
  e.action_ok = head * 2 > static_cast<int>(r.model.parts[static_cast<std::size_t>(f.action_part)].points.size());
  const auto& t = tool.truth;
  e.grasp = (f.grasp_point.value - world_T_tool * t.grasp_point).norm();
  e.tip = (f.tip.value - world_T_tool * t.tip).norm();
  e.heel = (f.heel.value - world_T_tool * t.heel).norm();
  e.centre = (f.action_centre.value - world_T_tool * t.action_centre).norm();
  const Eigen::Matrix3d R = world_T_tool.linear();
  if (task == Task::scoop) e.direction_deg = degrees_between(f.scoop_up.value, R * *t.scoop_up);
  if (task == Task::cut) e.direction_deg = degrees_between(f.edge_down.value, R * *t.edge_down);
  if (task == Task::scrape) {  // either side of a flat face
    const double d = degrees_between(f.face_normal.value, R * *t.face_normal);
    e.direction_deg = std::min(d, 180.0 - d);
  }
  return e;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void print_row(const std::string& name, Task task, const Errors& e) {
  std::printf("| %-15s | %-6s | %.2f | %s | %5.1f | %5.1f | %5.1f | %5.1f | %5.1f |\n", name.c_str(), std::string(tooluse::to_string(task)).c_str(),
              e.ari, e.action_ok ? "yes" : "NO ", 1000 * e.grasp, 1000 * e.tip, 1000 * e.heel, 1000 * e.centre, e.direction_deg);
}

}  // namespace

TEST_CASE("tools: complete clouds give segmentation and features close to the truth", "[perception][tool]") {
  std::printf("\ncomplete clouds (6000 points); errors in mm, direction in degrees\n"
              "| tool | task | ARI | head | grasp | tip | heel | centre | dir |\n|---|---|---|---|---|---|---|---|---|\n");
  std::vector<double> tips, heels, grasps;
  for (const auto& name : tooluse::kitchen_tool_names()) {
    const auto tool = tooluse::kitchen_tool(name);
    const Task task = primary_task(tool.truth);
    const Errors e = measure(tool, test_support::complete_cloud(tool.object, 6000, 11), task);
    print_row(name, task, e);
    INFO(name);
    CHECK(e.action_ok);
    CHECK(e.direction_deg < 10.0);
    CHECK(e.centre < 0.008);
    if (name == "mug_scoop") continue;  // its ring handle is not split off the body (see docs/perception.md)
    CHECK(e.ari > 0.85);
    CHECK(e.grasp < 0.003);
    CHECK(e.tip < 0.010);
    CHECK(e.heel < 0.006);
    tips.push_back(e.tip);
    heels.push_back(e.heel);
    grasps.push_back(e.grasp);
  }
  CHECK(median(tips) < 0.003);
  CHECK(median(heels) < 0.003);
  CHECK(median(grasps) < 0.002);
}

TEST_CASE("tools: single-view scans give features within a few millimetres", "[perception][tool][scan]") {
  std::printf("\nsingle-view scans (0.5 m, from above and aside); errors in mm, direction in degrees\n"
              "| tool | task | ARI | head | grasp | tip | heel | centre | dir |\n|---|---|---|---|---|---|---|---|---|\n");
  std::vector<double> tips, heels;
  for (const auto& name : tooluse::kitchen_tool_names()) {
    if (name == "mug_scoop") continue;
    const auto tool = tooluse::kitchen_tool(name);
    const Task task = primary_task(tool.truth);
    const Errors e = measure(tool, test_support::scanned_cloud(tool.object, Vector3d(0.3, -0.4, 1.0), 5), task);
    print_row(name, task, e);
    INFO(name);
    CHECK(e.action_ok);
    CHECK(e.ari > 0.7);
    CHECK(e.direction_deg < 15.0);
    CHECK(e.grasp < 0.008);
    CHECK(e.tip < 0.012);
    CHECK(e.heel < 0.012);
    tips.push_back(e.tip);
    heels.push_back(e.heel);
  }
  CHECK(median(tips) < 0.008);
  CHECK(median(heels) < 0.008);
}

TEST_CASE("tools: the acting part follows the task, and unsuitable tasks are reported", "[perception][tool]") {
  for (const auto& name : {"spatula_flat", "table_knife", "spoon", "ladle"}) {
    const auto tool = tooluse::kitchen_tool(name);
    const auto cloud = test_support::complete_cloud(tool.object, 5000, 3);
    for (Task task : tooluse::kAllTasks) {
      const auto r = p::perceive_tool(cloud.points, task);
      INFO(name << " " << tooluse::to_string(task));
      CHECK(r.features.usable == tool.truth.suits(task));
      if (!r.features.usable) CHECK_THAT(r.features.reason, Catch::Contains(std::string(tooluse::to_string(task))));
    }
  }
}

TEST_CASE("tools: a mug is found usable as a scoop, opening up", "[perception][tool]") {
  const auto tool = tooluse::kitchen_tool("mug_scoop");
  const auto r = p::perceive_tool(test_support::complete_cloud(tool.object, 6000, 2).points, Task::scoop);
  CHECK(r.features.usable);
  // Its ring handle stays on the body (one part), which tilts the opening a few degrees.
  CHECK(degrees_between(r.features.scoop_up.value, Vector3d::UnitZ()) < 8.0);
  CHECK(degrees_between(r.features.tool_T_task.value.linear().col(2), Vector3d::UnitZ()) < 8.0);
  CHECK((r.features.action_centre.value - tool.truth.action_centre).norm() < 0.008);
}

TEST_CASE("tools: rotated and upside-down clouds give the same features, transformed", "[perception][tool]") {
  const auto tool = tooluse::kitchen_tool("spatula_angled");
  const auto cloud = test_support::complete_cloud(tool.object, 6000, 4);
  const auto base = p::perceive_tool(cloud.points, Task::scrape).features;
  const std::vector<Eigen::Isometry3d> motions = {
      Eigen::Isometry3d(Eigen::Translation3d(0.4, -0.2, 0.8) * Eigen::AngleAxisd(std::numbers::pi, Vector3d::UnitX())),  // upside down
      Eigen::Isometry3d(Eigen::Translation3d(-1.0, 2.0, 0.1) * Eigen::AngleAxisd(2.1, Vector3d(1, -2, 0.5).normalized()))};
  for (const auto& T : motions) {
    const auto f = p::perceive_tool(test_support::transformed(cloud, T).points, Task::scrape).features;
    // The voxel grid is aligned with the cloud's axes: end points may move by about a voxel (3 mm).
    CHECK((f.grasp_point.value - T * base.grasp_point.value).norm() < 0.004);
    CHECK((f.tip.value - T * base.tip.value).norm() < 0.004);
    CHECK((f.heel.value - T * base.heel.value).norm() < 0.004);
    CHECK(degrees_between(f.major_axis.value, T.linear() * base.major_axis.value) < 2.0);
    const double face = degrees_between(f.face_normal.value, T.linear() * base.face_normal.value);
    CHECK(face < 3.0);
  }
}

TEST_CASE("tools: the same cloud gives bit-identical features", "[perception][tool]") {
  const auto tool = tooluse::kitchen_tool("chef_knife");
  const auto cloud = test_support::complete_cloud(tool.object, 4000, 8);
  const auto a = p::perceive_tool(cloud.points, Task::cut), b = p::perceive_tool(cloud.points, Task::cut);
  CHECK(a.model.labels == b.model.labels);
  CHECK(a.features.tip.value == b.features.tip.value);
  CHECK(a.features.blade_point.value == b.features.blade_point.value);
  CHECK(a.features.tool_T_task.value.matrix() == b.features.tool_T_task.value.matrix());
}

TEST_CASE("tools: the blade of a knife is found on its edge, pointing to the tip", "[perception][tool]") {
  for (const auto& name : {"table_knife", "chef_knife"}) {
    const auto tool = tooluse::kitchen_tool(name);
    const auto f = p::perceive_tool(test_support::complete_cloud(tool.object, 6000, 6).points, Task::cut).features;
    INFO(name);
    CHECK((f.blade_point.value - *tool.truth.blade_point).norm() < 0.004);
    CHECK(degrees_between(f.blade_direction.value, *tool.truth.blade_direction) < 8.0);
    CHECK(degrees_between(f.tool_T_task.value.linear().col(2), -*tool.truth.edge_down) < 8.0);  // spine up
  }
}

TEST_CASE("tools: the blade's full-depth edge ends where the edge starts to rise", "[perception][tool][scan]") {
  // A 16 cm blade 4 cm deep from a 10 cm handle: its edge straight to the tip, or straight to 55 %
  // of its length and then rising to the handle's line at the tip (a chef's knife's).
  const tooluse::ScanPlan plan;
  const double heel = 0.10, length = 0.16, edge = 0.035, spine = 0.005;
  for (const double point : {0.0, 1.0}) {
    const auto outline = tooluse::detail::blade_outline(heel, length, edge, spine, point);
    const auto tool = tooluse::detail::knife("knife", heel, {heel, 0.02, 0.012}, outline, 0.002, {heel + length, 0, 0}, {heel + 0.5 * length, -edge, 0});
    const double rise_from = heel + length * (1 - 0.45 * point), slope = edge / (0.45 * length);
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      const auto f = p::perceive_tool(plan.scan_tool(tool.object.mesh(), seed), Task::cut).features;
      INFO("point " << point << ", seed " << seed << ": the full edge ends at x = " << f.full_edge_end.value.x());
      REQUIRE(f.usable);
      if (point == 0) {
        CHECK(f.full_edge_end.value.x() > heel + length - 0.01);
      } else {  // from 1 cm before the rise to where the edge has risen 1 cm
        CHECK(f.full_edge_end.value.x() > rise_from - 0.01);
        CHECK(f.full_edge_end.value.x() < rise_from + 0.01 / slope);
      }
    }
  }
}

TEST_CASE("tools: bad clouds are refused or flagged with a reason", "[perception][tool][errors]") {
  using Catch::Contains;
  CHECK_THROWS_WITH(p::perceive_tool(tooluse::Points3(3, 0), Task::scrape), Contains("empty"));
  tooluse::Points3 nan = tooluse::Points3::Random(3, 100);
  nan(1, 17) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(p::perceive_tool(nan, Task::scrape), Contains("non-finite") && Contains("17"));
  CHECK_THROWS_WITH(p::perceive_tool(tooluse::Points3::Ones(3, 200), Task::scrape), Contains("all its points coincide"));
  CHECK_THROWS_WITH(p::perceive_tool(tooluse::Points3::Random(3, 10), Task::scrape), Contains("at least"));
  const auto tool = tooluse::kitchen_tool("spatula_flat");
  const auto cloud = test_support::complete_cloud(tool.object, 4000, 1);
  const auto mm = p::perceive_tool(1000.0 * cloud.points, Task::scrape);
  REQUIRE_FALSE(mm.warnings.empty());
  CHECK_THAT(mm.warnings.front(), Contains("millimetres"));
  CHECK((mm.features.tip.value / 1000.0 - tool.truth.tip).norm() < 0.005);  // still measured, in the cloud's units
  CHECK_THROWS_WITH(p::perceive_tool(1e7 * cloud.points, Task::scrape), Contains("no unit explains"));
  // One part only: a plain stick is not split, and says so.
  const auto stick = tooluse::sample_surface(tooluse::make_box({0.25, 0.02, 0.02}), 3000, 2);
  const auto one = p::perceive_tool(stick, Task::scrape);
  CHECK(one.model.parts.size() == 1);
  CHECK_FALSE(one.features.usable);
  CHECK(std::any_of(one.warnings.begin(), one.warnings.end(), [](const std::string& w) { return w.find("not split") != std::string::npos; }));
}

namespace {
/// A 12 cm handle and a 5 cm head at +x: `tines` teeth of equal width and gap across 2.6 cm, or
/// (0) a solid head with two slots closed 8 mm short of its end.
tooluse::TriangleMesh fork_like(int tines) {
  auto box_at = [](const Vector3d& size, const Vector3d& centre) {
    return tooluse::transformed(tooluse::make_box(size), Eigen::Affine3d(Eigen::Translation3d(centre)));
  };
  tooluse::TriangleMesh mesh = box_at({0.12, 0.014, 0.005}, {0.06, 0, 0});
  const double width = 0.026, thick = 0.003;
  if (tines == 0) {  // the slots split the head across, between solid strips and a solid end
    for (const double y : {-0.011, 0.0, 0.011}) mesh = tooluse::merged(mesh, box_at({0.042, 0.004, thick}, {0.141, y, 0}));
    mesh = tooluse::merged(mesh, box_at({0.008, width, thick}, {0.166, 0, 0}));
    return tooluse::merged(mesh, box_at({0.004, width, thick}, {0.122, 0, 0}));
  }
  const double tooth = width / (2 * tines - 1);
  mesh = tooluse::merged(mesh, box_at({0.015, width, thick}, {0.1275, 0, 0}));
  for (int k = 0; k < tines; ++k) mesh = tooluse::merged(mesh, box_at({0.035, tooth, thick}, {0.1525, -0.5 * width + (2 * k + 0.5) * tooth, 0}));
  return mesh;
}
}  // namespace

TEST_CASE("tools: a fork's tines are counted on its raw scan, and a fork does not cut", "[perception][tool][scan]") {
  const tooluse::ScanPlan plan;
  for (const int tines : {3, 4}) {
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      const auto r = p::perceive_tool(plan.scan_tool(fork_like(tines), seed), Task::cut);
      INFO(tines << " tines, seed " << seed);
      // a gap too narrow for the points beside it to tell from chance is not counted
      CHECK(r.model.end_teeth >= 3);
      CHECK(r.model.end_teeth <= tines);
      CHECK_FALSE(r.features.usable);
      CHECK_THAT(r.features.reason, Catch::Contains("tines"));
    }
  }
  // slots that close before the end are not tines; the solid face still scrapes
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const auto r = p::perceive_tool(plan.scan_tool(fork_like(0), seed), Task::scrape);
    CHECK(r.model.end_teeth == 1);
  }
  p::ToolModel model;
  CHECK_THROWS_WITH(p::count_end_teeth(model, tooluse::Points3::Zero(3, 2)), Catch::Contains("raw cloud"));
}

TEST_CASE("tools: a cloud sampled at random reads few teeth into a toothless end", "[perception][tool]") {
  // Points scattered at random leave gaps of every width; a gap counts only as wide as 5 points
  // beside it in a 3 mm slice. The bundled tools have no teeth: sampled whole (5 000 points, 5
  // seeds each) 1 of the 45 clouds reads 3 or more; 7 with 1.5 mm slices and 4 points.
  int toothed = 0;
  for (const auto& name : tooluse::kitchen_tool_names())
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      const auto r = p::perceive_tool(test_support::complete_cloud(tooluse::kitchen_tool(name).object, 5000, seed).points, Task::cut);
      toothed += r.model.end_teeth >= 3;
    }
  CHECK(toothed <= 3);
}

TEST_CASE("tools: where two segmentations explain a scan alike, the one with a part fit for the task is used", "[perception][tool][scan]") {
  // gen:cleaver:1 scanned as an episode scans it, seed 1: one box for blade and handle together
  // scores best, by less than the price of a part, and has no part fit to cut
  const tooluse::GeneratedTool g = tooluse::corpus_tool(*tooluse::parse_corpus_name("gen:cleaver:1"));
  const tooluse::Points3 cloud = tooluse::ScanPlan{}.scan_tool(g.scanned, 1);
  const p::PerceptionOptions options;
  const p::PreparedCloud prepared = p::preprocess(cloud, options.preprocess);
  const p::Segmentation best = p::segment_parts(prepared, options.segment);
  const double price = options.segment.part_price * prepared.diagonal;
  double previous = -std::numeric_limits<double>::infinity();
  const std::vector<p::Segmentation> others = p::equally_good_segmentations(prepared, best, options.segment);
  CHECK_FALSE(others.empty());
  for (const p::Segmentation& s : others) {
    CHECK(s.score <= best.score + price);
    CHECK(s.score >= previous);
    CHECK_FALSE((s.method == best.method && s.parts == best.parts && s.score == best.score));
    CHECK(static_cast<Eigen::Index>(s.labels.size()) == prepared.points.cols());
    previous = s.score;
  }
  const p::ToolPerception r = p::perceive_tool(cloud, Task::cut, options);
  INFO(r.features.reason);
  REQUIRE(r.features.usable);
  CHECK(r.model.parts.size() == 2);
  CHECK((r.features.grasp_point.value - g.shape.truth.grasp_point).norm() < 0.02);
  CHECK((r.features.tip.value - g.shape.truth.tip).norm() < 0.03);
  if (best.parts == 1)
    CHECK(std::any_of(r.warnings.begin(), r.warnings.end(), [](const std::string& w) { return w.find("one as good") != std::string::npos; }));
}

TEST_CASE("tools: a tool is held by a part a hand closes round, at its end, and acts with its far end", "[perception][tool][scan]") {
  // Scans, as an episode takes them, where the best-scoring pair held a spoon's bowl and cut with
  // its flat handle, held a spoon's neck with the bowl behind the hand, or held a spatula's face
  // and scooped with a hollow of its handle: each task the truth calls unfit is refused, and the
  // fit one is held on the truth's handle.
  struct Case {
    const char* tool;
    std::uint64_t seed;
    Task refused, usable;
  };
  for (const Case& c : {Case{"gen:spoon:9", 0, Task::cut, Task::scoop}, Case{"gen:spoon:9", 1, Task::cut, Task::scoop},
                        Case{"gen:spoon:19", 1, Task::cut, Task::scoop}, Case{"gen:ladle:26", 1, Task::cut, Task::scoop},
                        Case{"gen:spatula:6", 0, Task::scoop, Task::scrape}, Case{"gen:scraper:2", 0, Task::scoop, Task::scrape}}) {
    INFO(c.tool << " seed " << c.seed);
    const tooluse::GeneratedTool g = tooluse::corpus_tool(*tooluse::parse_corpus_name(c.tool));
    REQUIRE_FALSE(g.shape.truth.suits(c.refused));
    REQUIRE(g.shape.truth.suits(c.usable));
    const tooluse::Points3 cloud = tooluse::ScanPlan{}.scan_tool(g.scanned, c.seed);
    const p::ToolPerception refused = p::perceive_tool(cloud, c.refused);
    CHECK_FALSE(refused.features.usable);
    const p::ToolPerception usable = p::perceive_tool(cloud, c.usable);
    INFO(usable.features.reason);
    REQUIRE(usable.features.usable);
    // held on the truth's handle: the nearest of its parts' surfaces, within a handle's half thickness, is not the head
    const Vector3d grasp = usable.features.grasp_point.value;
    double nearest = std::numeric_limits<double>::infinity();
    int nearest_part = -1;
    for (std::size_t k = 0; k < g.shape.object.parts.size(); ++k) {
      const tooluse::Points3 surface = tooluse::sample_surface(g.shape.object.parts[k].mesh, 4000, 3);
      const double d = (surface.colwise() - grasp).colwise().norm().minCoeff();
      if (d < nearest) std::tie(nearest, nearest_part) = std::pair{d, static_cast<int>(k)};
    }
    CHECK(nearest_part != g.shape.truth.head_part);
    CHECK(nearest < 0.015);
  }
}
