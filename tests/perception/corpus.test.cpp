// The generated corpus: the same name gives the same object, every kind is generated, its truth
// agrees with its clean mesh where the answer is closed-form, and the scan defects do what they
// say.
#include <catch2/catch.hpp>
#include <cmath>

#include "tooluse/geometry/corpus.hpp"

using namespace tooluse;

namespace {
const LabelledPart& part(const LabelledObject& o, const std::string& name) {
  for (const auto& p : o.parts)
    if (p.name == name) return p;
  FAIL("no part " << name);
  return o.parts.front();
}
}  // namespace

TEST_CASE("generated objects are the same for the same name and differ between indices", "[geometry][corpus]") {
  for (const auto& kind : corpus_container_kinds()) {
    const auto a = corpus_container({kind, 7}), b = corpus_container({kind, 7}), c = corpus_container({kind, 8});
    INFO(kind);
    CHECK(a.scanned.vertices == b.scanned.vertices);
    CHECK(a.scanned.faces == b.scanned.faces);
    CHECK(a.shape.truth.depth == b.shape.truth.depth);
    CHECK(a.shape.truth.depth != c.shape.truth.depth);
  }
  for (const auto& kind : corpus_tool_kinds()) {
    const auto a = corpus_tool({kind, 3}), b = corpus_tool({kind, 3});
    INFO(kind);
    CHECK(a.scanned.vertices == b.scanned.vertices);
    CHECK(a.shape.truth.tip == b.shape.truth.tip);
  }
}

TEST_CASE("a generated container's truth is its clean mesh's rim, mouth and depth", "[geometry][corpus]") {
  for (const auto& kind : corpus_container_kinds())
    for (std::uint64_t index = 0; index < 10; ++index) {
      const auto g = corpus_container({kind, index});
      const ContainerTruth& t = g.shape.truth;
      const TriangleMesh& vessel = part(g.shape.object, "vessel").mesh;
      INFO(kind << " " << index);
      CHECK(vessel.vertices.row(2).maxCoeff() == Approx(t.depth).margin(1e-12));  // the rim is the top
      double mouth = 1e9;
      Vector3 ring = Vector3::Zero();
      int on_ring = 0;
      for (Eigen::Index v = 0; v < vessel.vertices.cols(); ++v)
        if (vessel.vertices(2, v) > t.depth - 1e-12) {
          mouth = std::min(mouth, vessel.vertices.col(v).head<2>().norm());
          ring += vessel.vertices.col(v);
          ++on_ring;
        }
      CHECK(mouth == Approx(t.mouth_radius).margin(1e-9));  // the inner top ring's nearest point to the axis
      CHECK((ring / on_ring - t.rim_centre).norm() < 1e-9);  // the rim centre is the ring's
      CHECK(t.rim_radius >= t.mouth_radius);
      CHECK(t.depth > 0.005);
    }
}

TEST_CASE("a generated tool's truth lies on its mesh, and its kind says what it is good for", "[geometry][corpus]") {
  for (const auto& kind : corpus_tool_kinds())
    for (std::uint64_t index = 0; index < 10; ++index) {
      const auto g = corpus_tool({kind, index});
      const ToolTruth& t = g.shape.truth;
      const TriangleMesh& head = g.shape.object.parts.at(static_cast<std::size_t>(t.head_part)).mesh;
      const TriangleMesh& handle = g.shape.object.parts.at(static_cast<std::size_t>(t.handle_part)).mesh;
      INFO(kind << " " << index);
      CHECK(head.vertices.row(0).maxCoeff() == Approx(t.tip.x()).margin(0.003));  // the tip is the far end
      CHECK(t.grasp_point.x() > handle.vertices.row(0).minCoeff());
      CHECK(t.grasp_point.x() < handle.vertices.row(0).maxCoeff());
      const double length = g.shape.object.mesh().vertices.row(0).maxCoeff() - g.shape.object.mesh().vertices.row(0).minCoeff();
      CHECK(length > 0.10);
      CHECK(length < 0.45);
      CHECK(t.cut == (kind.find("knife") != std::string::npos || kind == "cleaver"));
      CHECK(t.scoop == (kind == "spoon" || kind == "serving_spoon" || kind == "ladle"));
      CHECK(t.scrape == (kind != "fork"));
    }
}

TEST_CASE("the truth decides which tasks a tool and a container allow", "[geometry][corpus]") {
  const auto spoon = corpus_tool({"ladle", 0}).shape;
  ContainerTruth narrow, wide;
  narrow.mouth_radius = 0.5 * head_width(spoon) + 0.005;
  narrow.depth = 0.1;
  wide.mouth_radius = 0.5 * head_width(spoon) + 0.02;
  wide.depth = 0.1;
  CHECK_FALSE(task_possible(Task::scoop, spoon, &narrow));
  CHECK(task_possible(Task::scoop, spoon, &wide));
  wide.depth = 0.02;
  CHECK_FALSE(task_possible(Task::scoop, spoon, &wide));
  CHECK_FALSE(task_possible(Task::cut, spoon, nullptr));
  CHECK(task_possible(Task::cut, corpus_tool({"cleaver", 0}).shape, nullptr));
  CHECK_FALSE(task_possible(Task::scrape, corpus_tool({"fork", 0}).shape, &wide));
}

TEST_CASE("scan defects remove, move and add what they say", "[geometry][corpus]") {
  const TriangleMesh clean = make_vessel({{0, 0}, {0.05, 0}, {0.08, 0.06}}, 0.004, 64);
  const TriangleMesh under = with_scan_defects(clean, {.underside_missing = true}, 0.06, 1);
  CHECK(under.faces.cols() < clean.faces.cols());
  for (Eigen::Index k = 0; k < under.faces.cols(); ++k) {
    const Vector3 a = under.vertices.col(under.faces(0, k)), b = under.vertices.col(under.faces(1, k)), c = under.vertices.col(under.faces(2, k));
    const bool at_bottom = std::max({a.z(), b.z(), c.z()}) < -0.004 + 1e-9;
    CHECK_FALSE((at_bottom && (b - a).cross(c - a).normalized().z() < -0.7));
  }
  const TriangleMesh holed = with_scan_defects(clean, {.holes = 3, .hole_radius = 0.01}, 0.06, 2);
  CHECK(holed.faces.cols() < clean.faces.cols());
  const TriangleMesh ragged = with_scan_defects(clean, {.rim_raggedness = 0.003}, 0.06, 3);
  CHECK(ragged.vertices.row(2).maxCoeff() <= 0.06);
  CHECK(ragged.vertices.row(2).maxCoeff() > 0.06 - 0.003);
  CHECK(ragged.vertices.row(2).minCoeff() == clean.vertices.row(2).minCoeff());
  const TriangleMesh noisy = with_scan_defects(clean, {.noise = 0.0005}, 0.06, 4);
  const double rms = std::sqrt((noisy.vertices - clean.vertices).squaredNorm() / (3.0 * static_cast<double>(clean.vertices.cols())));
  CHECK(rms == Approx(0.0005).epsilon(0.1));
  const TriangleMesh flapped = with_scan_defects(clean, {.flaps = 4}, 0.06, 5);
  CHECK(flapped.faces.cols() == clean.faces.cols() + 4);
  CHECK(flapped.vertices.cols() == clean.vertices.cols() + 4);
}

TEST_CASE("generated names parse, and bad ones are refused naming the problem", "[geometry][corpus]") {
  const auto n = parse_corpus_name("gen:bowl:17");
  REQUIRE(n);
  CHECK(n->kind == "bowl");
  CHECK(n->index == 17);
  CHECK(n->str() == "gen:bowl:17");
  CHECK_FALSE(parse_corpus_name("bowl"));
  CHECK_THROWS_WITH(parse_corpus_name("gen:bowl"), Catch::Contains("gen:<kind>:<index>"));
  CHECK_THROWS_WITH(parse_corpus_name("gen:bowl:x1"), Catch::Contains("not a number"));
  CHECK_THROWS_WITH(corpus_container({"teapot", 0}), Catch::Contains("known: bowl"));
  CHECK_THROWS_WITH(corpus_tool({"whisk", 0}), Catch::Contains("known: spatula"));
}
