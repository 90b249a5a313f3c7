#pragma once
// URDF → RobotModel with urdfdom. The only header of the project that includes urdfdom.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <string_view>

#include "tooluse/core/error.hpp"
#include "tooluse/kinematics/robot_model.hpp"

namespace tooluse::kinematics {

namespace detail {

// urdfdom reports why a parse failed only through console_bridge; collect it for the Error.
class CollectUrdfMessages : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

inline Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  const double n = q.norm();
  if (!std::isfinite(n) || n < 1e-12) {
    T.matrix().setConstant(std::numeric_limits<double>::quiet_NaN());  // caught by the model's checks
    return T;
  }
  T.linear() = Eigen::Quaterniond(q.coeffs() / n).toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

inline Shape to_shape(const urdf::Pose& origin, const urdf::GeometrySharedPtr& geometry, const std::string& where) {
  if (!geometry) throw Error(where + " has no geometry");
  Shape s;
  s.link_T_shape = to_isometry(origin);
  if (!s.link_T_shape.matrix().allFinite()) throw Error(where + " has a non-finite origin");
  switch (geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*geometry);
      s.type = ShapeType::box;
      s.size = {b.dim.x, b.dim.y, b.dim.z};
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*geometry);
      s.type = ShapeType::cylinder;
      s.size = {c.radius, c.radius, c.length};
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& c = static_cast<const urdf::Sphere&>(*geometry);
      s.type = ShapeType::sphere;
      s.size = Eigen::Vector3d::Constant(c.radius);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*geometry);
      s.type = ShapeType::mesh;
      s.mesh_filename = m.filename;
      s.mesh_scale = {m.scale.x, m.scale.y, m.scale.z};
      s.size = Eigen::Vector3d::Zero();
      if (!s.mesh_scale.allFinite()) throw Error(where + " has a non-finite mesh scale");
      return s;
    }
  }
  if (!s.size.allFinite() || (s.size.array() <= 0).any())
    throw Error(where + " has a shape size that is not a positive number");
  return s;
}

/// urdfdom 3.0 passes parts of the text it could not parse to printf as the format itself, so a
/// '%' there reads or writes through garbage pointers (found by fuzz_urdf). Such text is refused
/// before urdfdom sees it; a '%' inside an XML comment is harmless and allowed.
inline void refuse_format_characters(std::string_view text, const std::string& source) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 4, "<!--") == 0) {
      const std::size_t end = text.find("-->", i + 4);
      if (end == std::string_view::npos) break;  // an unclosed comment: urdfdom's parser reports it
      i = end + 2;
      continue;
    }
    if (text[i] == '%')
      throw Error(source + " has a '%' outside a comment (character " + std::to_string(i + 1) +
                  "), which the URDF parser would misread as a printf format");
  }
}

/// The byte where `text` stops being well-formed UTF-8, or npos. TinyXML 2.6, urdfdom's parser,
/// steps past the end of its buffer on a malformed multi-byte character at the end of a name
/// (found by fuzz_urdf), and XML must be well-formed in its encoding anyway.
inline std::size_t first_invalid_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto lead = static_cast<unsigned char>(text[i]);
    const std::size_t length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xe ? 3 : (lead >> 3) == 0x1e ? 4 : 0;
    if (length == 0 || (length == 2 && lead < 0xc2) || i + length > text.size()) return i;
    for (std::size_t k = 1; k < length; ++k)
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) return i;
    i += length;
  }
  return std::string_view::npos;
}

/// urdfdom's model of the text; its console messages are collected into the error.
inline urdf::ModelInterfaceSharedPtr parse_with_urdfdom(std::string_view urdf_text, const std::string& source) {
  if (const std::size_t bad = first_invalid_utf8(urdf_text); bad != std::string_view::npos)
    throw Error(source + " is not valid UTF-8 at byte " + std::to_string(bad + 1));
  refuse_format_characters(urdf_text, source);
  urdf::ModelInterfaceSharedPtr urdf_model;
  std::string messages;
  {
    static std::mutex console_mutex;  // console_bridge's handler is process-wide
    const std::lock_guard<std::mutex> lock(console_mutex);
    CollectUrdfMessages collect;
    console_bridge::useOutputHandler(&collect);
    try {
      urdf_model = urdf::parseURDF(std::string(urdf_text));
    } catch (const std::exception& e) {
      collect.messages += std::string(collect.messages.empty() ? "" : "; ") + e.what();
      urdf_model.reset();
    }
    console_bridge::restorePreviousOutputHandler();
    messages = collect.messages;
  }
  if (!urdf_model) throw Error(source + " is not a valid URDF: " + (messages.empty() ? std::string("parse failed") : messages));
  return urdf_model;
}

inline Link to_link(const std::string& name, const urdf::Link& l, const std::string& source) {
  Link link;
  link.name = name;
  const std::string where = "link '" + name + "' in " + source;
  if (l.inertial) {
    Inertial in;
    in.mass = l.inertial->mass;
    in.link_T_com = to_isometry(l.inertial->origin);
    const auto& i = *l.inertial;
    in.inertia << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
    if (!std::isfinite(in.mass) || in.mass < 0 || !in.inertia.allFinite() || !in.link_T_com.matrix().allFinite())
      throw Error(where + " has an inertial block with a negative or non-finite number");
    link.inertial = in;
  }
  for (const auto& c : l.collision_array)
    if (c) link.collisions.push_back(to_shape(c->origin, c->geometry, "a collision of " + where));
  for (const auto& v : l.visual_array)
    if (v) link.visuals.push_back(to_shape(v->origin, v->geometry, "a visual of " + where));
  return link;
}

inline Joint to_joint(const std::string& name, const urdf::Joint& uj, const std::unordered_map<std::string, int>& link_index,
                      const std::string& source) {
  Joint j;
  j.name = name;
  const std::string where = "joint '" + name + "' in " + source;
  switch (uj.type) {
    case urdf::Joint::FIXED: j.type = JointType::fixed; break;
    case urdf::Joint::REVOLUTE: j.type = JointType::revolute; break;
    case urdf::Joint::CONTINUOUS: j.type = JointType::continuous; break;
    case urdf::Joint::PRISMATIC: j.type = JointType::prismatic; break;
    case urdf::Joint::FLOATING:
    case urdf::Joint::PLANAR:
    case urdf::Joint::UNKNOWN:
      throw Error(where + " has a type tooluse does not support (only fixed, revolute, continuous, prismatic)");
  }
  const auto parent = link_index.find(uj.parent_link_name);
  const auto child = link_index.find(uj.child_link_name);
  if (parent == link_index.end()) throw Error(where + " has parent link '" + uj.parent_link_name + "', which does not exist");
  if (child == link_index.end()) throw Error(where + " has child link '" + uj.child_link_name + "', which does not exist");
  j.parent_link = parent->second;
  j.child_link = child->second;
  j.parent_T_joint = to_isometry(uj.parent_to_joint_origin_transform);
  j.axis = {uj.axis.x, uj.axis.y, uj.axis.z};
  if (uj.limits) {
    j.limits.lower = uj.limits->lower;
    j.limits.upper = uj.limits->upper;
    j.limits.velocity = uj.limits->velocity;
    j.limits.effort = uj.limits->effort;
  } else if (j.type == JointType::revolute || j.type == JointType::prismatic) {
    throw Error(where + " is " + to_string(j.type) + " but has no <limit>");
  }
  if (uj.safety) {
    j.limits.soft_lower = uj.safety->soft_lower_limit;
    j.limits.soft_upper = uj.safety->soft_upper_limit;
    // urdfdom fills both with 0 when a safety controller gives only k_velocity
    if (j.limits.soft_lower == 0.0 && j.limits.soft_upper == 0.0) {
      j.limits.soft_lower = -std::numeric_limits<double>::infinity();
      j.limits.soft_upper = std::numeric_limits<double>::infinity();
    }
  }
  if (uj.mimic) j.mimic = Mimic{uj.mimic->joint_name, uj.mimic->multiplier, uj.mimic->offset};
  return j;
}

}  // namespace detail

/// Parses URDF text. Throws tooluse::Error with urdfdom's own diagnosis (missing links, two roots,
/// unparsable numbers, unknown joint types) or the model's checks (see RobotModel::build).
inline RobotModel parse_urdf(std::string_view urdf_text, const std::string& source = "URDF text") {
  const urdf::ModelInterfaceSharedPtr urdf_model = detail::parse_with_urdfdom(urdf_text, source);
  std::vector<Link> links;
  std::unordered_map<std::string, int> link_index;
  for (const auto& [name, l] : urdf_model->links_) {
    link_index.emplace(name, static_cast<int>(links.size()));
    links.push_back(detail::to_link(name, *l, source));
  }
  std::vector<Joint> joints;
  for (const auto& [name, uj] : urdf_model->joints_) joints.push_back(detail::to_joint(name, *uj, link_index, source));
  try {
    return RobotModel::build(urdf_model->getName(), std::move(links), std::move(joints));
  } catch (const Error& e) {
    throw Error(source + ": " + std::string(e.what()).substr(std::string("tooluse: ").size()));
  }
}

/// The largest URDF file read, in bytes (a real robot's is well under 1 MiB).
inline constexpr std::uintmax_t max_urdf_file_bytes = 64ull << 20;

/// Reads and parses a URDF file; errors name the file.
inline RobotModel load_urdf(const std::filesystem::path& path) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > max_urdf_file_bytes)
    throw Error("URDF file '" + path.string() + "' is " + std::to_string(bytes) + " bytes, more than the " + std::to_string(max_urdf_file_bytes) + " read");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open URDF file '" + path.string() + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_urdf(text.str(), "URDF file '" + path.string() + "'");
}

}  // namespace tooluse::kinematics
