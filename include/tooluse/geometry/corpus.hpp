#pragma once
// A generated corpus of kitchen objects: every kind of container and tool drawn from seeded
// ranges of size, proportion and make, with the defects real scans come with (open single-layer
// surfaces, holes, a missing underside, ragged rims, surface noise, stray flaps), and the ground
// truth of every feature perception extracts. Named `gen:<kind>:<index>`; the same name gives the
// same mesh on every platform. A development set: breadth to judge a change on, not a target.
//
// Frames as in kitchen.hpp: tools along +x from the handle's butt, containers with the inner
// bottom centre at the origin and the opening towards +z.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/core/random.hpp"
#include "tooluse/core/task.hpp"
#include "tooluse/geometry/kitchen.hpp"

namespace tooluse {

/// A corpus object's name: `gen:<kind>:<index>`.
struct CorpusName {
  std::string kind;
  std::uint64_t index = 0;
  std::string str() const { return "gen:" + kind + ":" + std::to_string(index); }
};

inline std::vector<std::string> corpus_container_kinds() { return {"bowl", "cup", "mug", "pan", "pot", "bucket", "dish", "plate", "jar"}; }
inline std::vector<std::string> corpus_tool_kinds() {
  return {"spatula", "turner", "scraper", "chef_knife", "paring_knife", "table_knife", "bread_knife", "cleaver", "spoon", "serving_spoon", "ladle", "fork"};
}

/// The scan defects applied to a corpus mesh (all off: the clean mesh).
struct ScanDefects {
  bool single_layer = false;     ///< containers: only the inner surface, an open sheet
  int holes = 0;                 ///< faces removed around this many surface points
  double hole_radius = 0;        ///< m
  bool underside_missing = false;  ///< the downward faces at the bottom removed (it stood on a table)
  double rim_raggedness = 0;     ///< m: rim vertices lowered by up to this
  double noise = 0;              ///< m: Gaussian displacement of every vertex
  int flaps = 0;                 ///< stray triangles hanging off the surface (non-manifold bits)
};

namespace detail {

inline std::uint64_t corpus_seed(const std::string& kind, std::uint64_t index) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the kind, then the index mixed in
  for (unsigned char c : kind) h = (h ^ c) * 1099511628211ull;
  return h ^ (index * 0x9E3779B97F4A7C15ull);
}

inline std::string known_list(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// A mesh with the faces for which `drop` holds removed (unused vertices stay; they carry no surface).
template <class Drop>
TriangleMesh without_faces(const TriangleMesh& mesh, Drop drop) {
  std::vector<Eigen::Index> kept;
  for (Eigen::Index k = 0; k < mesh.faces.cols(); ++k)
    if (!drop(k)) kept.push_back(k);
  TriangleMesh out;
  out.vertices = mesh.vertices;
  out.faces.resize(3, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) out.faces.col(static_cast<Eigen::Index>(i)) = mesh.faces.col(kept[i]);
  return out;
}

inline Vector3 face_centroid(const TriangleMesh& m, Eigen::Index k) {
  return (m.vertices.col(m.faces(0, k)) + m.vertices.col(m.faces(1, k)) + m.vertices.col(m.faces(2, k))) / 3.0;
}
/// The face's unit normal; +z for a face without area (a flap off it stays finite).
inline Vector3 face_normal(const TriangleMesh& m, Eigen::Index k) {
  const Vector3 a = m.vertices.col(m.faces(0, k)), b = m.vertices.col(m.faces(1, k)), c = m.vertices.col(m.faces(2, k));
  const Vector3 n = (b - a).cross(c - a);
  return n.norm() > 1e-15 ? Vector3(n.normalized()) : Vector3::UnitZ();
}

}  // namespace detail

/// `mesh` as a scanner would have captured it with `defects`; `top` is the rim's height (z) for
/// the raggedness. Deterministic for a seed.
inline TriangleMesh with_scan_defects(TriangleMesh mesh, const ScanDefects& defects, double top, std::uint64_t seed) {
  if (mesh.faces.cols() == 0) return mesh;
  Rng rng(seed);
  const double bottom_z = mesh.vertices.row(2).minCoeff();
  if (defects.underside_missing)
    mesh = detail::without_faces(mesh, [&](Eigen::Index k) {
      return detail::face_centroid(mesh, k).z() < bottom_z + 0.002 && detail::face_normal(mesh, k).z() < -0.7;
    });
  if (defects.holes > 0 && defects.hole_radius > 0) {
    std::vector<Vector3> centres;
    for (int h = 0; h < defects.holes; ++h) centres.push_back(detail::face_centroid(mesh, static_cast<Eigen::Index>(rng.index(static_cast<std::uint64_t>(mesh.faces.cols())))));
    mesh = detail::without_faces(mesh, [&](Eigen::Index k) {
      const Vector3 c = detail::face_centroid(mesh, k);
      return std::any_of(centres.begin(), centres.end(), [&](const Vector3& h) { return (c - h).norm() < defects.hole_radius; });
    });
  }
  for (Eigen::Index v = 0; v < mesh.vertices.cols(); ++v) {
    if (defects.rim_raggedness > 0 && mesh.vertices(2, v) > top - 1e-6) mesh.vertices(2, v) -= defects.rim_raggedness * rng.uniform();
    if (defects.noise > 0)
      for (int i = 0; i < 3; ++i) mesh.vertices(i, v) += defects.noise * rng.normal();
  }
  if (defects.flaps > 0 && mesh.faces.cols() > 0) {
    const Eigen::Index n = mesh.vertices.cols();
    mesh.vertices.conservativeResize(3, n + defects.flaps);
    Eigen::Matrix3Xi faces(3, mesh.faces.cols() + defects.flaps);
    faces << mesh.faces, Eigen::Matrix3Xi::Zero(3, defects.flaps);
    for (int f = 0; f < defects.flaps; ++f) {
      // a sliver on one existing edge, out to a new vertex a few millimetres off: three faces can share that edge
      const Eigen::Index k = static_cast<Eigen::Index>(rng.index(static_cast<std::uint64_t>(mesh.faces.cols())));
      const int a = mesh.faces(0, k), b = mesh.faces(1, k);
      const Vector3 off = detail::face_normal(mesh, k) * 0.004 + 0.5 * (mesh.vertices.col(a) + mesh.vertices.col(b));
      mesh.vertices.col(n + f) = off;
      faces.col(mesh.faces.cols() + f) << a, b, static_cast<int>(n + f);
    }
    mesh.faces = faces;
  }
  return mesh;
}

namespace detail {

/// The defects a seed draws: each kind of defect on its share of the corpus.
inline ScanDefects draw_defects(Rng& rng, bool container) {
  ScanDefects d;
  d.single_layer = container && rng.uniform() < 0.2;
  if (container && rng.uniform() < 0.3) {  // a tool's few large faces would lose whole sides
    d.holes = 1 + static_cast<int>(rng.index(3));
    d.hole_radius = rng.uniform(0.005, 0.015);
  }
  d.underside_missing = container && !d.single_layer && rng.uniform() < 0.3;  // a sheet's underside is its inside
  d.rim_raggedness = container && rng.uniform() < 0.3 ? rng.uniform(0.001, 0.003) : 0.0;
  d.noise = rng.uniform() < 0.5 ? rng.uniform(0.0001, 0.0006) : 0.0;
  d.flaps = rng.uniform() < 0.2 ? 1 + static_cast<int>(rng.index(4)) : 0;
  return d;
}

/// A smooth inner profile (radius, z) from the bottom's flat of radius `bottom` up to the rim
/// (`rim`, `depth`); `belly` > 0 bulges the wall outwards (a rounded bowl), < 0 inwards.
inline std::vector<Eigen::Vector2d> curved_profile(double bottom, double rim, double depth, double belly, int steps = 6) {
  std::vector<Eigen::Vector2d> p{{0, 0}, {bottom, 0}};
  for (int i = 1; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    p.emplace_back(bottom + (rim - bottom) * std::sqrt(t) * (1 - belly) + (rim - bottom) * t * belly, depth * t);
  }
  return p;
}

/// The inner radius of a profile at height z (linear between its points).
inline double profile_radius(const std::vector<Eigen::Vector2d>& inner, double z) {
  for (std::size_t i = 1; i < inner.size(); ++i)
    if (z <= inner[i].y() && inner[i].y() > inner[i - 1].y())
      return inner[i - 1].x() + (inner[i].x() - inner[i - 1].x()) * (z - inner[i - 1].y()) / (inner[i].y() - inner[i - 1].y());
  return inner.back().x();
}

struct VesselMake {
  std::vector<Eigen::Vector2d> inner;
  double wall = 0.004;
  double stretch_y = 1.0;  ///< oval dishes
  int segments = 64;
};

/// The vessel's labelled object and truth; the single-layer variant keeps the inner surface only.
inline ProceduralContainer corpus_vessel(const std::string& name, const VesselMake& v, bool single_layer) {
  ProceduralContainer c;
  c.object.name = name;
  const TriangleMesh mesh = single_layer ? make_revolved(v.inner, v.segments, 1.0, v.stretch_y) : make_vessel(v.inner, v.wall, v.segments, 1.0, v.stretch_y);
  c.object.parts = {{"vessel", mesh}};
  const Eigen::Vector2d top = v.inner.back();
  c.truth.depth = top.y();
  c.truth.rim_centre = {0, 0, top.y()};
  const double r = top.x() + (single_layer ? 0.0 : v.wall / 2);
  c.truth.rim_radius = 0.5 * (r + v.stretch_y * r);
  c.truth.mouth_radius = std::min(1.0, v.stretch_y) * top.x();
  return c;
}

inline ProceduralContainer draw_container(const CorpusName& n, Rng& rng, bool single_layer) {
  const std::string& kind = n.kind;
  const std::string name = n.str();
  VesselMake v;
  v.wall = std::exp(rng.uniform(std::log(0.001), std::log(0.01)));
  auto outer_radius = [&](double z) { return profile_radius(v.inner, z) + (single_layer ? 0.0 : v.wall); };
  auto side_handle = [&](ProceduralContainer& c, double height, double rise, double length, double side) {
    // a bar from the outer wall outwards, tilted up by `rise` (radians), reaching 2 mm into the wall
    const double w = rng.uniform(0.015, 0.03), t = rng.uniform(0.008, 0.016);
    const Eigen::Affine3d pose = Eigen::Translation3d(side * (outer_radius(height) - 0.002), 0, height) * Eigen::AngleAxisd(side > 0 ? -rise : rise, Vector3::UnitY());
    c.object.parts.push_back({"handle", transformed(box_at({length, w, t}, {side * length / 2, 0, 0}), pose)});
  };
  if (kind == "bowl") {
    const double rim = rng.uniform(0.05, 0.175), depth = rim * rng.uniform(0.25, 0.8);
    v.inner = curved_profile(rim * rng.uniform(0.3, 0.85), rim, depth, rng.uniform(-0.3, 0.6));
    v.wall = std::min(v.wall, 0.5 * v.inner[1].x());
    return corpus_vessel(name, v, single_layer);
  }
  if (kind == "cup" || kind == "mug") {
    const double rim = rng.uniform(0.03, 0.05), depth = rng.uniform(0.06, 0.11);
    v.inner = curved_profile(rim * rng.uniform(0.85, 1.0), rim, depth, 0.0, 3);
    ProceduralContainer c = corpus_vessel(name, v, single_layer);
    if (kind == "mug") {
      const double R = rng.uniform(0.018, 0.032), tube = rng.uniform(0.004, 0.007);
      const double centre_z = rng.uniform(0.45, 0.6) * depth;
      // its ends on the wall, give or take the wall's flare between them
      const double wall_x = 0.5 * (outer_radius(centre_z - R) + outer_radius(centre_z + R));
      const Eigen::Affine3d pose(Eigen::Translation3d(wall_x - 0.3 * tube, 0, centre_z));
      c.object.parts.push_back({"handle", transformed(make_tube_arc(R, tube, -std::numbers::pi / 2, std::numbers::pi / 2), pose)});
    }
    return c;
  }
  if (kind == "pan") {
    const double rim = rng.uniform(0.09, 0.15), depth = rng.uniform(0.025, 0.06);
    v.inner = curved_profile(rim * rng.uniform(0.65, 0.85), rim, depth, rng.uniform(0.0, 0.5), 4);
    v.wall = std::clamp(v.wall, 0.002, 0.006);
    ProceduralContainer c = corpus_vessel(name, v, single_layer);
    // a long handle from just below the rim, often rising above it
    side_handle(c, depth - rng.uniform(0.005, 0.02), rng.uniform(0.0, 25.0) * std::numbers::pi / 180, rng.uniform(0.12, 0.22), 1.0);
    return c;
  }
  if (kind == "pot") {
    const double rim = rng.uniform(0.08, 0.13), depth = rng.uniform(0.09, 0.17);
    v.inner = curved_profile(rim * rng.uniform(0.92, 1.0), rim, depth, 0.0, 2);
    ProceduralContainer c = corpus_vessel(name, v, single_layer);
    const double height = depth - rng.uniform(0.01, 0.04), length = rng.uniform(0.03, 0.05);
    for (double side : {-1.0, 1.0}) side_handle(c, height, 0.0, length, side);
    return c;
  }
  if (kind == "bucket") {
    const double rim = rng.uniform(0.09, 0.14), depth = rng.uniform(0.14, 0.24);
    v.inner = curved_profile(rim * rng.uniform(0.75, 0.9), rim, depth, 1.0, 2);
    v.wall = std::clamp(v.wall, 0.0015, 0.006);
    return corpus_vessel(name, v, single_layer);
  }
  if (kind == "dish") {
    const double rim = rng.uniform(0.08, 0.15), depth = rng.uniform(0.03, 0.06);
    v.inner = curved_profile(rim * rng.uniform(0.8, 0.95), rim, depth, 1.0, 2);
    v.stretch_y = rng.uniform(0.55, 0.85);
    return corpus_vessel(name, v, single_layer);
  }
  if (kind == "plate") {
    const double rim = rng.uniform(0.09, 0.14), depth = rng.uniform(0.012, 0.025);
    v.inner = curved_profile(rim * rng.uniform(0.6, 0.8), rim, depth, 0.3, 3);
    v.wall = std::clamp(v.wall, 0.002, 0.006);
    return corpus_vessel(name, v, single_layer);
  }
  if (kind == "jar") {
    const double body = rng.uniform(0.035, 0.06), neck = body * rng.uniform(0.5, 0.8), depth = rng.uniform(0.09, 0.16);
    const double shoulder = depth * rng.uniform(0.7, 0.85);
    v.inner = {{0, 0}, {body, 0}, {body, shoulder}, {neck, shoulder + 0.6 * (depth - shoulder)}, {neck, depth}};
    v.wall = std::clamp(v.wall, 0.0015, 0.005);
    return corpus_vessel(name, v, single_layer);
  }
  throw Error("unknown generated container kind '" + kind + "' (known: " + known_list(corpus_container_kinds()) + ")");
}

/// A knife's blade outline in the tool's xy plane, from the heel at x = `heel_x`: the edge at
/// y = -`edge`, the spine at +`spine`, `length` long, the tip's shape set by `point` (0: a square
/// end, 1: the edge rising to the spine).
inline std::vector<Eigen::Vector2d> blade_outline(double heel_x, double length, double edge, double spine, double point) {
  const double rise_from = heel_x + length * (1 - 0.45 * point);
  if (point <= 0) return {{heel_x, -edge}, {heel_x + length, -edge}, {heel_x + length, spine}, {heel_x, spine}};
  return {{heel_x, -edge}, {rise_from, -edge}, {heel_x + length, spine * (1 - point)}, {heel_x + length - 0.002, spine}, {heel_x, spine}};
}

inline ProceduralTool draw_knife(const std::string& name, Rng& rng, double blade_length, double edge, double spine, double point,
                                 double handle_length, double handle_width, double handle_thickness) {
  const double thickness = rng.uniform(0.0012, 0.003);
  const std::vector<Eigen::Vector2d> outline = blade_outline(handle_length, blade_length, edge, spine, point);
  const Vector3 tip = point > 0 ? Vector3(handle_length + blade_length, spine * (1 - point), 0) : Vector3(handle_length + blade_length, -edge, 0);
  return knife(name, handle_length, {handle_length, handle_width, handle_thickness}, outline, thickness, tip,
               {handle_length + 0.5 * blade_length, -edge, 0});
}

/// The handle as a round rod instead of a flat bar (the same length, its width the diameter).
inline void round_handle(ProceduralTool& t, double length, double diameter) {
  const TriangleMesh rod = make_revolved({{0, 0}, {0.5 * diameter, 0}, {0.5 * diameter, length}, {0, length}}, 16);
  t.object.parts[static_cast<std::size_t>(t.truth.handle_part)].mesh = transformed(rod, Eigen::Affine3d(Eigen::AngleAxisd(std::numbers::pi / 2, Vector3::UnitY())));
}

inline ProceduralTool draw_tool(const CorpusName& n, Rng& rng) {
  const std::string& kind = n.kind;
  const std::string name = n.str();
  const double handle_length = rng.uniform(0.09, 0.2), handle_width = rng.uniform(0.015, 0.03), handle_thickness = rng.uniform(0.008, 0.022);
  const bool round = rng.uniform() < 0.35;
  ProceduralTool t;
  if (kind == "spatula" || kind == "turner" || kind == "scraper") {
    const bool scraper = kind == "scraper";
    const double length = scraper ? rng.uniform(0.03, 0.06) : rng.uniform(0.06, 0.13), width = scraper ? rng.uniform(0.05, 0.09) : rng.uniform(0.045, 0.1);
    const double pitch = kind == "turner" ? rng.uniform(10.0, 35.0) * std::numbers::pi / 180 : 0.0;
    const double handle = scraper ? 0.05 + 0.5 * handle_length : handle_length;  // a scraper's is short and stout
    t = flat_tool(name, handle, {handle, handle_width, scraper ? std::max(handle_thickness, 0.015) : handle_thickness}, {length, width, rng.uniform(0.0012, 0.004)},
                  pitch);
  } else if (kind == "chef_knife") {
    t = draw_knife(name, rng, rng.uniform(0.14, 0.23), rng.uniform(0.03, 0.05), rng.uniform(0.003, 0.008), 1.0, handle_length, handle_width, handle_thickness);
  } else if (kind == "paring_knife") {
    t = draw_knife(name, rng, rng.uniform(0.06, 0.1), rng.uniform(0.012, 0.02), rng.uniform(0.002, 0.005), 0.8, rng.uniform(0.08, 0.11), handle_width,
                   std::max(handle_thickness, 0.014));
  } else if (kind == "table_knife") {
    t = draw_knife(name, rng, rng.uniform(0.09, 0.12), rng.uniform(0.008, 0.014), rng.uniform(0.002, 0.005), 0.5, rng.uniform(0.09, 0.12), handle_width,
                   handle_thickness);
  } else if (kind == "bread_knife") {
    t = draw_knife(name, rng, rng.uniform(0.18, 0.25), rng.uniform(0.018, 0.028), rng.uniform(0.002, 0.005), 0.3, handle_length, handle_width, handle_thickness);
  } else if (kind == "cleaver") {
    t = draw_knife(name, rng, rng.uniform(0.14, 0.2), rng.uniform(0.06, 0.1), rng.uniform(0.0, 0.01), 0.0, handle_length, handle_width,
                   std::max(handle_thickness, 0.014));
  } else if (kind == "spoon" || kind == "serving_spoon" || kind == "ladle") {
    const double a = kind == "spoon" ? rng.uniform(0.022, 0.035) : kind == "serving_spoon" ? rng.uniform(0.035, 0.05) : rng.uniform(0.035, 0.05);
    const double b = kind == "ladle" ? a * rng.uniform(0.9, 1.0) : a * rng.uniform(0.6, 0.8);
    const double c = kind == "ladle" ? a * rng.uniform(0.7, 1.0) : a * rng.uniform(0.3, 0.5);
    const double length = kind == "spoon" ? rng.uniform(0.1, 0.16) : kind == "ladle" ? rng.uniform(0.2, 0.3) : rng.uniform(0.16, 0.24);
    t = spoon_like(name, {length, rng.uniform(0.01, 0.02), rng.uniform(0.003, 0.008)}, {a, b, c}, rng.uniform(0.0012, 0.003));
  } else if (kind == "fork") {
    // a flat head of tines: good for none of the three tasks
    t.object.name = name;
    const double length = rng.uniform(0.1, 0.16), head = rng.uniform(0.04, 0.06), width = rng.uniform(0.02, 0.03), thick = rng.uniform(0.002, 0.004);
    const int tines = 3 + static_cast<int>(rng.index(2));
    TriangleMesh head_mesh = box_at({0.3 * head, width, thick}, {length + 0.15 * head, 0, 0});
    const double tine_w = width / (2 * tines - 1);
    for (int k = 0; k < tines; ++k)
      head_mesh = merged(head_mesh, box_at({0.7 * head, tine_w, thick}, {length + 0.3 * head + 0.35 * head, -0.5 * width + (2 * k + 0.5) * tine_w, 0}));
    t.object.parts = {{"handle", handle_box(length, rng.uniform(0.01, 0.018), rng.uniform(0.003, 0.006))}, {"head", head_mesh}};
    t.truth.grasp_point = {length / 2, 0, 0};
    t.truth.heel = {length, 0, 0};
    t.truth.tip = {length + head, 0, 0};
    t.truth.action_centre = {length + 0.5 * head, 0, 0};
    t.truth.face_normal = Vector3::UnitZ();
    return t;
  } else {
    throw Error("unknown generated tool kind '" + kind + "' (known: " + known_list(corpus_tool_kinds()) + ")");
  }
  if (round && kind != "spoon" && kind.find("knife") == std::string::npos)
    round_handle(t, t.truth.grasp_point.x() * 2, std::max(handle_width, handle_thickness));
  return t;
}

}  // namespace detail

/// `gen:<kind>:<index>` parsed; nothing when `name` does not start with `gen:`. Throws on a
/// malformed index.
inline std::optional<CorpusName> parse_corpus_name(const std::string& name) {
  if (name.rfind("gen:", 0) != 0) return std::nullopt;
  const auto colon = name.find(':', 4);
  if (colon == std::string::npos || colon == 4 || colon + 1 == name.size())
    throw Error("a generated object is named gen:<kind>:<index>, not '" + name + "'");
  const std::string index = name.substr(colon + 1);
  if (index.find_first_not_of("0123456789") != std::string::npos || index.size() > 18)
    throw Error("the index of '" + name + "' is not a number");
  return CorpusName{name.substr(4, colon - 4), std::stoull(index)};
}

/// `gen:KIND:INDEX` or `gen:KIND:A-B` (KIND `all`: every one of `kinds`) as the names it stands
/// for, each checked against `kinds`. Throws naming the item when it is malformed, names an
/// unknown kind, or its range is empty or longer than 100 000 objects.
inline std::vector<std::string> expand_corpus_names(const std::string& item, const std::vector<std::string>& kinds) {
  if (item.rfind("gen:", 0) != 0) throw Error("'" + item + "' is not a generated object's name (gen:KIND:INDEX or gen:KIND:A-B)");
  const auto colon = item.find(':', 4);
  const auto dash = colon == std::string::npos ? std::string::npos : item.find('-', colon);
  const std::string range_end = dash == std::string::npos ? std::string() : item.substr(dash + 1);
  const CorpusName first = *parse_corpus_name(item.substr(0, dash));
  const CorpusName last = dash == std::string::npos ? first : *parse_corpus_name("gen:" + first.kind + ":" + range_end);
  if (last.index < first.index || last.index - first.index >= 100000) throw Error("the range of '" + item + "' is empty or too long");
  const bool all = first.kind == "all";
  if (!all && std::find(kinds.begin(), kinds.end(), first.kind) == kinds.end())
    throw Error("'" + item + "': no generated kind '" + first.kind + "' (" + detail::known_list(kinds) + ", or all)");
  std::vector<std::string> out;
  for (const std::string& kind : all ? kinds : std::vector<std::string>{first.kind})
    for (std::uint64_t i = first.index; i <= last.index; ++i) out.push_back(CorpusName{kind, i}.str());
  return out;
}

/// A generated object: its clean shape with the truth, the defects its scan has, and the mesh as
/// scanned. The simulation holds the clean shape (a real bowl has no holes); the camera sees the
/// scanned one.
template <class Shape>
struct Generated {
  Shape shape;
  ScanDefects defects;
  TriangleMesh scanned;
};
using GeneratedContainer = Generated<ProceduralContainer>;
using GeneratedTool = Generated<ProceduralTool>;

inline GeneratedContainer corpus_container(const CorpusName& n) {
  Rng rng(detail::corpus_seed(n.kind, n.index));
  GeneratedContainer g;
  g.defects = detail::draw_defects(rng, true);
  g.shape = detail::draw_container(n, rng, g.defects.single_layer);
  const std::uint64_t seed = rng.bits();
  for (std::size_t k = 0; k < g.shape.object.parts.size(); ++k) {
    const LabelledPart& part = g.shape.object.parts[k];
    const TriangleMesh seen = with_scan_defects(part.mesh, part.name == "vessel" ? g.defects : ScanDefects{.noise = g.defects.noise}, g.shape.truth.depth, seed + k);
    g.scanned = k == 0 ? seen : merged(g.scanned, seen);
  }
  return g;
}

inline GeneratedTool corpus_tool(const CorpusName& n) {
  Rng rng(detail::corpus_seed(n.kind, n.index));
  GeneratedTool g;
  g.defects = detail::draw_defects(rng, false);
  g.shape = detail::draw_tool(n, rng);
  g.scanned = with_scan_defects(g.shape.object.mesh(), g.defects, std::numeric_limits<double>::infinity(), rng.bits());
  return g;
}

/// The head's width across the handle (tool frame y), of the truth's acting part.
inline double head_width(const ProceduralTool& t) {
  const TriangleMesh& head = t.object.parts.at(static_cast<std::size_t>(t.truth.head_part)).mesh;
  return head.vertices.row(1).maxCoeff() - head.vertices.row(1).minCoeff();
}

/// Whether the truth says the task can be done with this tool (and container): the tool is fit
/// for it, and for a scrape the mouth is at least 3 cm across its narrowest half-width, for a
/// scoop the head fits through the mouth with 1 cm to spare on each side and the container is at
/// least 3 cm deep.
inline bool task_possible(Task task, const ProceduralTool& tool, const ContainerTruth* container) {
  if (!tool.truth.suits(task)) return false;
  if (task == Task::cut) return true;
  if (!container) return false;
  if (task == Task::scrape) return container->mouth_radius >= 0.03;
  return head_width(tool) + 0.02 <= 2 * container->mouth_radius && container->depth >= 0.03;
}

}  // namespace tooluse
