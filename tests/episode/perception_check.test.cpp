// Container perception from the episode's head camera, measured on a fixed slice of the generated
// corpus (the whole corpus is `tooluse eval-perception`'s): the share within the bounds,
// and every scan either perceived with finite errors or refused with a reason.
#include <catch2/catch.hpp>
#include <cmath>

#include "tooluse/episode/perception_check.hpp"

using namespace tooluse;

TEST_CASE("the head camera sees generated containers within bounds", "[episode][perception][corpus]") {
  const episode::RobotSetup& robot = episode::bundled_pr2();
  int scans = 0, within = 0;
  for (const auto& kind : corpus_container_kinds())
    for (std::uint64_t index = 0; index < 6; ++index) {
      const GeneratedContainer g = corpus_container({kind, index});
      const episode::EpisodeObject object{g.shape.object.name, g.shape.object.mesh(), std::nullopt, g.scanned};
      const episode::ContainerPerceptionCheck c = episode::check_container_perception(object, g.shape.truth, robot, {});
      INFO(object.name << ": " << c.error);
      ++scans;
      within += c.within();
      if (!c.perceived) {
        CHECK_FALSE(c.error.empty());
        continue;
      }
      CHECK(std::isfinite(c.opening_error_deg + c.rim_centre_error + c.rim_radius_error + c.depth_error + c.depth_bound));
    }
  // 54 scans; on gen:all:100-199 at three seeds 98.2 % were within bounds (docs/perception.md)
  CHECK(within >= 0.95 * scans);
}

TEST_CASE("a rim is no wider than the cloud: a pan's handle edge is not taken for it", "[episode][perception][corpus]") {
  // gen:pan:17, seed 0: a single-layer pan whose handle's edge, seen on a short arc, fitted a
  // 1.5 m circle that outscored the real rim by its length
  const GeneratedContainer g = corpus_container({"pan", 17});
  const episode::EpisodeObject object{g.shape.object.name, g.shape.object.mesh(), std::nullopt, g.scanned};
  const episode::ContainerPerceptionCheck c = episode::check_container_perception(object, g.shape.truth, episode::bundled_pr2(), {});
  REQUIRE(c.perceived);
  CHECK(c.rim_centre_error < 0.01);
  CHECK(std::abs(c.rim_radius_error) < 0.01);
  CHECK(c.within());
}

TEST_CASE("a generated name is an episode object: the body clean, the camera's mesh with its defects", "[episode][corpus]") {
  const auto object = episode::kitchen_container_object("gen:pan:4");
  const GeneratedContainer g = corpus_container({"pan", 4});
  CHECK(object.mesh.vertices == g.shape.object.mesh().vertices);
  REQUIRE(object.scanned);
  CHECK(object.scanned->vertices == g.scanned.vertices);
  CHECK(&object.seen_mesh() == &*object.scanned);
  CHECK_THROWS_WITH(episode::kitchen_tool_object("gen:whisk:0"), Catch::Contains("known: spatula"));
}
