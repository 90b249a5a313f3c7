#pragma once
// A task as a type: what `simulate` asks of it, and what it hands the task at each step.
//
// A task T is a type with
//   typename T::Material                 default-constructible: what it put in the world
//   typename T::Parameters               with `above_height` (m: the approach, lowered when out
//                                        of reach) and `tolerances.position` (m)
//   std::string name() const             "scrape"
//   std::string metric_name() const      what its verdict measures
//   bool needs_container() const         whether a container stands on the table
//   const Parameters& parameters() const
//   perception::ToolPerception perceive_tool(const Points3& cloud, const perception::PerceptionOptions&) const
//   void place_material(Stage&, Material&)                   may throw Refusal
//   template <int N> auto skill(const Stage&, const Material&, const Parameters&) const
//                                        a skills::Skill for a chain of N joints
//   std::vector<Vector3d> material_positions(const Material&) const      for recording
//   sim::Metric verdict(const Stage&, const Material&) const
// and may add
//   double collision_cell(const perception::ToolPerception&, double cell) const   the tool's grid cell
//   double physics_dt() const                                             s per physics step its material
//                                                                         needs (sim::WorldOptions's 2 ms)
//   double contact_breaking_threshold() const                             m, Bullet's, that its material
//                                                                         needs (sim::WorldOptions's 2 cm)
//   double broadphase_margin() const                                      m, Bullet's, that its material
//                                                                         needs (sim::WorldOptions's 2 mm)
//   double settle_seconds(const Stage&, const Material&) const            stillness before the skill (1 s)
//   void after_settle(Stage&, Material&)                                  e.g. look at the material again
//   void step(Stage&, Material&)                                          before every physics step
//   std::vector<std::pair<Parameters, std::string>> choices(const Stage&, const Parameters&) const
//                                        the skill's free goals (which rim point), each with what
//                                        it is in words, best first: the first the rehearsal
//                                        finds within reach is used (default: the parameters)
//   Eigen::Isometry3d link_T_tool(const perception::ToolFeatures&) const  the grasp (default: the
//                                                                         perceived grasp frame in the gripper)
// `EpisodeTask<T, N>` checks the required part; examples/08_pour.cpp writes one from scratch.
#include <concepts>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tooluse/episode/robot.hpp"
#include "tooluse/episode/scene.hpp"
#include "tooluse/perception/pipeline.hpp"
#include "tooluse/sim/materials.hpp"
#include "tooluse/sim/robot.hpp"
#include "tooluse/skills/skill.hpp"

namespace tooluse::episode {

/// Thrown by a task's steps to end the episode with this reason (a refusal, said before the
/// material is touched, or a material that cannot be placed). Other exceptions end it too, with
/// their message.
class Refusal : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The container as the episode put it on the table, and as the head camera saw it.
struct ContainerInScene {
  TriangleMesh mesh;                      ///< world frame
  Eigen::Isometry3d world_T_container = Eigen::Isometry3d::Identity();  ///< the given mesh's frame
  btRigidBody* body = nullptr;
  double top = 0, bottom = 0;             ///< world z of its highest point and of the table under it
  perception::ContainerModel model;       ///< perceived, world frame
};

/// What a task's steps see of the episode, filled in as the episode is built.
struct Stage {
  sim::World& world;
  const RobotSetup& robot;
  const EpisodeOptions& options;
  EpisodeResult& result;                  ///< warnings and counts the task may add to
  Vector3d place = Vector3d::Zero();      ///< world: where the container (or material) stands on the table
  double container_yaw = 0;               ///< rad the container stands turned about the vertical from its mesh's frame
  std::vector<Eigen::Isometry3d> head_views;  ///< the head camera's poses, world frame
  std::vector<Eigen::Isometry3d> raised_head_views;  ///< the same from RobotSetup::world_p_camera_raised
  Eigen::Isometry3d root_T_world = Eigen::Isometry3d::Identity();  ///< world → the chain's root (goals are in the root frame)
  perception::ToolPerception tool;        ///< tool frame
  skills::ToolInHand held;                ///< how the hand holds it
  std::optional<ContainerInScene> container;
  sim::Robot* robot_body = nullptr;
  btRigidBody* tool_body = nullptr;

  const perception::ToolPart& action_part() const { return tool.model.parts.at(static_cast<std::size_t>(tool.features.action_part)); }
  /// The hand's pose in the chain's root frame, now.
  Eigen::Isometry3d root_T_hand() const { return root_T_world * robot_body->world_T_link(robot.hand()); }
  /// The shoulder in a frame given as frame_T_world.
  Vector3d shoulder_in(const Eigen::Isometry3d& frame_T_world) const { return frame_T_world * robot.world_p_shoulder; }
  /// The perceived rim in the chain's root frame.
  perception::Rim rim_in_root() const {
    perception::Rim rim = container->model.rim;
    rim.centre = root_T_world * rim.centre;
    rim.normal = root_T_world.linear() * rim.normal;
    rim.major_direction = root_T_world.linear() * rim.major_direction;
    return rim;
  }
};

/// The required part of a task type (the header comment lists the optional part).
template <class T, int N>
concept EpisodeTask = std::default_initializable<typename T::Material> && requires(const T& task, T& mutable_task, Stage& stage,
                                                                                   const Stage& seen, typename T::Material& material,
                                                                                   const typename T::Material& placed, const Points3& cloud,
                                                                                   const perception::PerceptionOptions& perception,
                                                                                   control::PhaseInput<N>& in, control::PhaseOutput<N>& out) {
  { task.name() } -> std::convertible_to<std::string>;
  { task.metric_name() } -> std::convertible_to<std::string>;
  { task.needs_container() } -> std::same_as<bool>;
  { task.parameters() } -> std::convertible_to<const typename T::Parameters&>;
  { task.parameters().above_height } -> std::convertible_to<double>;
  { task.parameters().tolerances.position } -> std::convertible_to<double>;
  { task.perceive_tool(cloud, perception) } -> std::same_as<perception::ToolPerception>;
  mutable_task.place_material(stage, material);
  task.template skill<N>(seen, placed, task.parameters()).sequence.update(in, out);
  { task.material_positions(placed) } -> std::same_as<std::vector<Vector3d>>;
  { task.verdict(seen, placed) } -> std::same_as<sim::Metric>;
};

}  // namespace tooluse::episode
