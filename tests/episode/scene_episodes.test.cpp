// Episodes in scenes unlike the default one: a long-handled pan turned with its handle towards
// the arm, a wide bowl beyond the arm's reach, a bucket filled deeper than its live grains reach, a
// jar whose contents are seen only from higher up.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <string>
#include <numbers>

#include "tooluse/episode/episode.hpp"
#include "tooluse/episode/robot.hpp"
#include "tooluse/geometry/corpus.hpp"

using namespace tooluse;

TEST_CASE("a long-handled pan turned with its handle towards the arm is scraped on a rim point away from the handle", "[skills][sim][corpus]") {
  const std::string name = "gen:pan:1";
  const GeneratedContainer truth = corpus_container(*parse_corpus_name(name));
  episode::EpisodeOptions o;
  o.container_yaw = std::numbers::pi;
  const auto r = episode::run_episode(Task::scrape, episode::kitchen_tool_object("gen:spatula:0"), episode::kitchen_container_object(name), o);
  INFO(r.reason);
  for (const auto& w : r.warnings) INFO(w);
  CHECK(r.success);
  // the handle's direction from the truth: the clean mesh's point farthest from the rim's centre
  const TriangleMesh mesh = truth.shape.object.mesh();
  Eigen::Index far = 0;
  for (Eigen::Index v = 0; v < mesh.vertices.cols(); ++v)
    if ((mesh.vertices.col(v) - truth.shape.truth.rim_centre).head<2>().norm() > (mesh.vertices.col(far) - truth.shape.truth.rim_centre).head<2>().norm()) far = v;
  const Eigen::Vector3d handle = r.world_T_container.linear() * (mesh.vertices.col(far) - truth.shape.truth.rim_centre);
  REQUIRE(r.goals.size() == 3);
  const Eigen::Vector3d edge = episode::bundled_pr2().world_T_root * r.goals[1].target;
  const Eigen::Vector3d out = edge - r.world_T_container * truth.shape.truth.rim_centre;
  const double angle = std::acos(out.head<2>().normalized().dot(handle.head<2>().normalized())) * 180 / std::numbers::pi;
  INFO("the rim point scraped on is " << angle << "° round the rim from the handle");
  CHECK(angle > 20);
}

TEST_CASE("a wide bowl beyond the arm's reach is scraped into from a base driven closer", "[skills][sim][corpus]") {
  episode::EpisodeOptions o;
  o.container_offset = {0.28, -0.20, 0};  // gen:bowl:7 (35 cm across) 1.23 m ahead
  const auto r = episode::run_episode(Task::scrape, episode::kitchen_tool_object("gen:spatula:0"), episode::kitchen_container_object("gen:bowl:7"), o);
  INFO(r.reason);
  CHECK(r.success);
  CHECK(r.base_advance > 0);
  CHECK_FALSE(r.out_of_reach);
}

TEST_CASE("a bucket filled beyond the live grains' count rests them on a bed, as high as the fill says", "[skills][sim][corpus]") {
  const std::string name = "gen:bucket:0";
  const ContainerTruth truth = corpus_container(*parse_corpus_name(name)).shape.truth;
  episode::EpisodeOptions o;
  o.max_grains = 100;
  o.max_sim_seconds = 0.1;  // the fill is what is judged, not the scoop
  const auto r = episode::run_episode(Task::scoop, episode::kitchen_tool_object("gen:ladle:0"), episode::kitchen_container_object(name), o);
  INFO(r.reason);
  CHECK(r.grains_poured == 100);
  CHECK(r.grains_settled_in == 100);
  CHECK(r.grains_bed > 50);
  // 100 loose grains (58 % of their volume) fill a layer over the mouth's area, down from the fill level
  const double layer = 100 * (4.0 / 3.0) * std::numbers::pi * std::pow(o.grains.radius, 3) / 0.58 / (std::numbers::pi * truth.mouth_radius * truth.mouth_radius);
  CHECK(r.grains_bed_depth == Approx((1 - o.grains_fill) * truth.depth + layer).margin(0.01));
  o.grains_bed = false;
  const auto bottom = episode::run_episode(Task::scoop, episode::kitchen_tool_object("gen:ladle:0"), episode::kitchen_container_object(name), o);
  CHECK(bottom.grains_poured == 100);
  CHECK(bottom.grains_bed == 0);
}

TEST_CASE("contents the head cannot see down a jar's neck are looked for again from the torso raised", "[skills][sim][corpus]") {
  // gen:jar:1 placed and turned as on seed 3 of a sweep that turns containers any way: from the
  // usual height the camera sees neither the bottom nor the grains within the mouth
  episode::EpisodeOptions o;
  o.seed = 3;
  o.container_yaw_spread = 3.1416;  // as `--set episode.container_yaw_spread=3.1416` gives it
  const auto r = episode::run_episode(Task::scoop, episode::kitchen_tool_object("gen:spoon:2"), episode::kitchen_container_object("gen:jar:1"), o);
  INFO(r.reason);
  CHECK(std::any_of(r.warnings.begin(), r.warnings.end(), [](const std::string& w) { return w.find("head raised") != std::string::npos; }));
  CHECK(r.reason.find("too shallow") == std::string::npos);
  CHECK(r.goals.size() == 4);  // above, insert, scoop, lift: planned from the contents seen
  CHECK(r.phases.size() == 4);
}
