#pragma once
// A procedural kitchen: tools and containers made of labelled parts, with known dimensions and
// the ground truth of every feature perception extracts. They are the default scene of the
// examples and the fixtures of the tests.
//
// Tool frame: x along the handle from its butt (x = 0) towards the head, z the normal of the
// head's face (the concave side of a spoon's bowl), y = z × x.
// Container frame: the inner bottom centre at the origin, the opening towards +z.
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/core/task.hpp"
#include "tooluse/geometry/primitives.hpp"

namespace tooluse {

struct LabelledPart {
  std::string name;
  TriangleMesh mesh;
};

/// An object made of parts: one mesh with a part label per face.
struct LabelledObject {
  std::string name;
  std::vector<LabelledPart> parts;

  TriangleMesh mesh() const {
    TriangleMesh out;
    for (const auto& p : parts) out = out.faces.cols() == 0 ? p.mesh : merged(out, p.mesh);
    return out;
  }
  /// The part index of every face of mesh().
  std::vector<int> face_labels() const {
    std::vector<int> labels;
    for (std::size_t k = 0; k < parts.size(); ++k) labels.insert(labels.end(), static_cast<std::size_t>(parts[k].mesh.faces.cols()), static_cast<int>(k));
    return labels;
  }
};

/// What perception should find on a tool, in the tool frame.
struct ToolTruth {
  int handle_part = 0;
  int head_part = 1;              ///< the part that acts (the only non-handle part here)
  Vector3 grasp_point = Vector3::Zero();
  Vector3 handle_axis = Vector3::UnitX();  ///< unit, from the butt towards the head
  Vector3 tip = Vector3::Zero();          ///< the head's far end
  Vector3 heel = Vector3::Zero();         ///< the head's end nearest the handle
  Vector3 action_centre = Vector3::Zero();
  std::optional<Vector3> face_normal;     ///< flat heads (either sign)
  std::optional<Vector3> scoop_up;        ///< concave heads: the opening
  std::optional<Vector3> blade_point;     ///< blades: the edge at the middle of the blade's length
  std::optional<Vector3> blade_direction; ///< blades: along the edge, towards the tip
  std::optional<Vector3> edge_down;       ///< blades: from the spine towards the edge
  bool scrape = false, scoop = false, cut = false;  ///< what it is good for
  bool suits(Task t) const { return t == Task::scrape ? scrape : t == Task::scoop ? scoop : cut; }
};

struct ProceduralTool {
  LabelledObject object;
  ToolTruth truth;
};

/// What perception should find on a container, in the container frame.
struct ContainerTruth {
  Vector3 opening_axis = Vector3::UnitZ();
  Vector3 rim_centre = Vector3::Zero();  ///< at the top of the wall
  double rim_radius = 0;                 ///< of the wall's middle at the top (oval: the mean of its half-axes)
  double mouth_radius = 0;               ///< the opening's inside at the top (oval: its smaller half-axis)
  double depth = 0;                      ///< from the rim to the inner bottom
};

struct ProceduralContainer {
  LabelledObject object;
  ContainerTruth truth;
};

namespace detail {
inline TriangleMesh box_at(const Vector3& size, const Vector3& centre) {
  return transformed(make_box(size), Eigen::Affine3d(Eigen::Translation3d(centre)));
}
inline TriangleMesh handle_box(double length, double width, double thickness) {
  return box_at({length, width, thickness}, {length / 2, 0, 0});
}
inline ProceduralTool flat_tool(std::string name, double handle_length, Vector3 handle, Vector3 blade, double pitch) {
  ProceduralTool t;
  t.object.name = std::move(name);
  const Eigen::Affine3d joint = Eigen::Translation3d(handle_length, 0, 0) * Eigen::AngleAxisd(pitch, Vector3::UnitY());
  t.object.parts = {{"handle", handle_box(handle_length, handle.y(), handle.z())},
                    {"blade", transformed(box_at(blade, {blade.x() / 2, 0, 0}), joint)}};
  t.truth.grasp_point = {handle_length / 2, 0, 0};
  t.truth.heel = joint * Vector3(0, 0, 0);
  t.truth.tip = joint * Vector3(blade.x(), 0, 0);
  t.truth.action_centre = joint * Vector3(blade.x() / 2, 0, 0);
  t.truth.face_normal = joint.linear() * Vector3::UnitZ();
  t.truth.scrape = true;
  return t;
}
inline ProceduralTool knife(std::string name, double handle_length, Vector3 handle, std::vector<Eigen::Vector2d> blade,
                            double blade_thickness, Vector3 tip, Vector3 blade_point) {
  ProceduralTool t;
  t.object.name = std::move(name);
  double y_low = 1e9, y_high = -1e9, x_high = -1e9;
  for (const auto& p : blade) {
    y_low = std::min(y_low, p.y());
    y_high = std::max(y_high, p.y());
    x_high = std::max(x_high, p.x());
  }
  t.object.parts = {{"handle", handle_box(handle_length, handle.y(), handle.z())}, {"blade", make_prism(blade, blade_thickness)}};
  t.truth.grasp_point = {handle_length / 2, 0, 0};
  t.truth.heel = {handle_length, 0.5 * (y_low + y_high), 0};
  t.truth.tip = tip;
  t.truth.action_centre = {0.5 * (handle_length + x_high), 0.5 * (y_low + y_high), 0};
  t.truth.face_normal = Vector3::UnitZ();
  t.truth.blade_point = blade_point;
  t.truth.blade_direction = Vector3::UnitX();
  t.truth.edge_down = -Vector3::UnitY();
  t.truth.cut = true;
  t.truth.scrape = true;
  return t;
}
inline ProceduralTool spoon_like(std::string name, Vector3 handle, Vector3 bowl_axes, double shell) {
  ProceduralTool t;
  t.object.name = std::move(name);
  const double overlap = std::min(0.5 * bowl_axes.x(), 0.003);  // the bowl meets the handle's end
  const double centre_x = handle.x() + bowl_axes.x() - overlap;
  t.object.parts = {{"handle", handle_box(handle.x(), handle.y(), handle.z())},
                    {"bowl", transformed(make_shell(bowl_axes.x(), bowl_axes.y(), bowl_axes.z(), shell),
                                         Eigen::Affine3d(Eigen::Translation3d(centre_x, 0, 0)))}};
  t.truth.grasp_point = {handle.x() / 2, 0, 0};
  t.truth.heel = {centre_x - bowl_axes.x(), 0, 0};
  t.truth.tip = {centre_x + bowl_axes.x(), 0, 0};
  t.truth.action_centre = {centre_x, 0, -bowl_axes.z() / 2};
  t.truth.scoop_up = Vector3::UnitZ();
  t.truth.scoop = true;
  t.truth.scrape = true;  // a rim wipes the underside of a bowl as it wipes a face
  return t;
}
}  // namespace detail

inline std::vector<std::string> kitchen_tool_names() {
  return {"spatula_flat", "spatula_angled", "table_knife", "chef_knife", "spoon",
          "ladle",        "paint_scraper",  "wooden_spoon", "mug_scoop"};
}

/// One of kitchen_tool_names(); throws naming the known tools otherwise.
inline ProceduralTool kitchen_tool(const std::string& name) {
  using detail::flat_tool;
  if (name == "spatula_flat") return flat_tool(name, 0.16, {0.16, 0.022, 0.012}, {0.10, 0.08, 0.003}, 0.0);
  if (name == "spatula_angled") return flat_tool(name, 0.16, {0.16, 0.022, 0.012}, {0.10, 0.08, 0.003}, 20.0 * std::numbers::pi / 180);
  if (name == "paint_scraper") return flat_tool(name, 0.10, {0.10, 0.03, 0.022}, {0.05, 0.07, 0.0015}, 0.0);
  if (name == "table_knife")
    return detail::knife(name, 0.10, {0.10, 0.02, 0.014}, {{0.10, -0.014}, {0.205, -0.014}, {0.22, -0.005}, {0.22, 0.0}, {0.10, 0.004}},
                         0.002, {0.22, -0.0025, 0}, {0.16, -0.014, 0});
  if (name == "chef_knife")
    return detail::knife(name, 0.12, {0.12, 0.025, 0.02}, {{0.12, -0.045}, {0.25, -0.045}, {0.32, 0.0}, {0.12, 0.008}}, 0.0025,
                         {0.32, 0, 0}, {0.22, -0.045, 0});
  if (name == "spoon") return detail::spoon_like(name, {0.14, 0.012, 0.004}, {0.032, 0.021, 0.012}, 0.0015);
  if (name == "ladle") return detail::spoon_like(name, {0.24, 0.016, 0.005}, {0.045, 0.045, 0.04}, 0.002);
  if (name == "wooden_spoon") return detail::spoon_like(name, {0.22, 0.016, 0.01}, {0.035, 0.025, 0.014}, 0.004);
  if (name == "mug_scoop") {
    // A mug held by its handle: the body is the head, its opening the scoop's.
    ProceduralTool t;
    t.object.name = name;
    const double r = 0.038, wall = 0.004, depth = 0.09, R = 0.028, tube = 0.006;
    const double body_x = R + tube + r + wall;  // the handle's far side at x = 0
    const double arc_x = body_x - (r + wall);                   // arc ends on the outer wall
    const Eigen::Affine3d handle_pose(Eigen::Translation3d(arc_x, 0, 0.05) * Eigen::AngleAxisd(std::numbers::pi, Vector3::UnitZ()));
    t.object.parts = {{"handle", transformed(make_tube_arc(R, tube, -std::numbers::pi / 2, std::numbers::pi / 2), handle_pose)},
                      {"body", transformed(make_vessel({{0, 0}, {r, 0}, {r, depth}}, wall, 48), Eigen::Affine3d(Eigen::Translation3d(body_x, 0, 0)))}};
    t.truth.grasp_point = {arc_x - R, 0, 0.05};
    t.truth.heel = {body_x - r - wall, 0, 0.05};
    t.truth.tip = {body_x + r + wall, 0, 0.05};
    t.truth.action_centre = {body_x, 0, (depth - wall) / 2};
    t.truth.scoop_up = Vector3::UnitZ();
    t.truth.scoop = true;
    return t;
  }
  std::string known;
  for (const auto& n : kitchen_tool_names()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown procedural tool '" + name + "' (known: " + known + ")");
}

inline std::vector<std::string> kitchen_container_names() {
  return {"bowl_small", "bowl", "bowl_large", "mug", "deep_pot", "frying_pan", "jar", "two_handled_pot"};
}

namespace detail {
inline ProceduralContainer vessel(std::string name, std::vector<Eigen::Vector2d> inner, double wall) {
  ProceduralContainer c;
  c.object.name = std::move(name);
  c.object.parts = {{"vessel", make_vessel(inner, wall, 64)}};
  c.truth.depth = inner.back().y();
  c.truth.rim_centre = {0, 0, inner.back().y()};
  c.truth.rim_radius = inner.back().x() + wall / 2;
  c.truth.mouth_radius = inner.back().x();
  return c;
}
}  // namespace detail

/// One of kitchen_container_names(); throws naming the known containers otherwise.
inline ProceduralContainer kitchen_container(const std::string& name) {
  using detail::vessel;
  if (name == "bowl_small") return vessel(name, {{0, 0}, {0.035, 0}, {0.06, 0.045}}, 0.004);
  if (name == "bowl") return vessel(name, {{0, 0}, {0.05, 0}, {0.08, 0.06}}, 0.004);
  if (name == "bowl_large") return vessel(name, {{0, 0}, {0.07, 0}, {0.11, 0.06}, {0.12, 0.08}}, 0.005);
  if (name == "deep_pot") return vessel(name, {{0, 0}, {0.10, 0}, {0.10, 0.16}}, 0.003);
  if (name == "jar") return vessel(name, {{0, 0}, {0.045, 0}, {0.045, 0.09}, {0.032, 0.11}, {0.032, 0.125}}, 0.003);
  if (name == "mug") {
    ProceduralContainer c = vessel(name, {{0, 0}, {0.038, 0}, {0.038, 0.09}}, 0.004);
    const Eigen::Affine3d pose(Eigen::Translation3d(0.042, 0, 0.05));
    c.object.parts.push_back({"handle", transformed(make_tube_arc(0.028, 0.006, -std::numbers::pi / 2, std::numbers::pi / 2), pose)});
    return c;
  }
  if (name == "frying_pan") {
    ProceduralContainer c = vessel(name, {{0, 0}, {0.09, 0}, {0.12, 0.045}}, 0.004);
    c.object.parts.push_back({"handle", detail::box_at({0.18, 0.025, 0.015}, {0.108 + 0.09, 0, 0.025})});
    return c;
  }
  if (name == "two_handled_pot") {
    ProceduralContainer c = vessel(name, {{0, 0}, {0.11, 0}, {0.11, 0.12}}, 0.003);
    for (double side : {-1.0, 1.0})
      c.object.parts.push_back({"handle", detail::box_at({0.04, 0.05, 0.012}, {side * (0.113 + 0.02 - 0.002), 0, 0.095})});
    return c;
  }
  std::string known;
  for (const auto& n : kitchen_container_names()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown procedural container '" + name + "' (known: " + known + ")");
}

}  // namespace tooluse
