#include "tooluse/sim/robot.hpp"

#include <catch2/catch.hpp>

#include "kinematics/test_support.hpp"
#include "tooluse/geometry/pool.hpp"
#include "tooluse/geometry/primitives.hpp"
#include "tooluse/geometry/procedural.hpp"
#include "tooluse/sim/materials.hpp"
#include "tooluse/sim/recording.hpp"

namespace sim = tooluse::sim;
namespace kin = tooluse::kinematics;
using Eigen::Vector3d;
using Catch::Contains;

namespace {

const std::vector<std::string> arm_joints{"torso_lift_joint",     "r_shoulder_pan_joint", "r_shoulder_lift_joint",
                                          "r_upper_arm_roll_joint", "r_elbow_flex_joint", "r_forearm_roll_joint",
                                          "r_wrist_flex_joint",   "r_wrist_roll_joint"};

Eigen::VectorXd start_q() {
  Eigen::VectorXd q(8);
  q << 0.1, -0.6, 0.3, -1.2, -1.4, 0.3, -0.9, 0.2;
  return q;
}

sim::RobotOptions arm_options() {
  sim::RobotOptions o;
  o.active_joints = arm_joints;
  for (int i = 0; i < 8; ++i) o.initial_positions[arm_joints[i]] = start_q()[i];
  o.locked_positions = {{"l_shoulder_pan_joint", 1.5}, {"l_shoulder_lift_joint", 1.2}, {"l_elbow_flex_joint", -2.0},
                        {"r_gripper_l_finger_joint", 0.3}, {"l_gripper_l_finger_joint", 0.3}};
  return o;
}

Eigen::Isometry3d at(const Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p;
  return T;
}

/// A bowl on the table (as the triangle mesh, or as convex pieces) with grains poured into it.
struct BowlWithGrains {
  tooluse::BowlDimensions bowl;
  Vector3d origin;
  sim::Grains grains;
  BowlWithGrains(sim::World& world, int count, bool as_pieces, double rest_speed = 0.0, double wake_speed = 0.0)
      : origin(world.options().table_top_centre + Vector3d(0, 0, bowl.wall)),
        grains(with_bowl(world, as_pieces), origin + Vector3d(0, 0, 0.01), bowl.bottom_radius, options(count, rest_speed, wake_speed)) {}
  sim::World& with_bowl(sim::World& world, bool as_pieces) const {
    if (as_pieces)
      world.add_static_compound("bowl", tooluse::bowl_convex_pieces(bowl), at(origin));
    else
      world.add_static_mesh("bowl", tooluse::make_bowl(bowl), at(origin));
    return world;
  }
  static sim::GrainsOptions options(int count, double rest_speed, double wake_speed) {
    sim::GrainsOptions g;
    g.count = count;
    g.radius = 0.008;
    g.rest_speed = rest_speed;
    g.wake_speed = wake_speed;
    return g;
  }
};

}  // namespace

TEST_CASE("simulated link poses agree with the kinematic chain", "[sim]") {
  sim::World world;
  sim::Robot robot(world, test_support::pr2(), arm_options());
  REQUIRE(robot.dof() == 8);
  CHECK(robot.joint_names() == arm_joints);
  const kin::Chain chain = kin::Chain::build(test_support::pr2(), "base_footprint", "r_gripper_tool_frame");
  kin::ChainData<double> fk(chain);
  tooluse::Rng rng(3);
  for (int t = 0; t < 10; ++t) {
    const Eigen::VectorXd q = test_support::random_q(chain, rng);
    robot.set_positions(q);
    kin::forward_kinematics(chain, q, fk);
    const Eigen::Isometry3d T = robot.world_T_link("r_gripper_tool_frame");
    CHECK((T.translation() - fk.tip.world_p).norm() < 1e-9);
    CHECK((T.linear() - fk.tip.world_R).norm() < 1e-9);
  }
}

TEST_CASE("the PR2 holds its pose under gravity", "[sim]") {
  sim::World world;
  sim::Robot robot(world, test_support::pr2(), arm_options());
  robot.hold_positions(start_q());
  world.run_for(10.0);
  const Eigen::VectorXd drift = robot.positions() - start_q();
  CHECK(drift.cwiseAbs().maxCoeff() < 2e-3);
  CHECK(robot.velocities().cwiseAbs().maxCoeff() < 1e-3);
}

TEST_CASE("commanded joint velocities are tracked and joint limits hold", "[sim]") {
  sim::World world;
  sim::Robot robot(world, test_support::pr2(), arm_options());
  Eigen::VectorXd command = Eigen::VectorXd::Zero(8);
  command[4] = 0.3;  // elbow flex
  command[2] = -0.2;  // shoulder lift
  robot.command_velocities(command);
  world.run_for(0.2);
  const Eigen::VectorXd q0 = robot.positions();
  world.run_for(0.5);
  const Eigen::VectorXd mean_velocity = (robot.positions() - q0) / 0.5;
  CHECK(mean_velocity[4] == Approx(0.3).margin(0.01));
  CHECK(mean_velocity[2] == Approx(-0.2).margin(0.01));
  CHECK(std::abs(mean_velocity[1]) < 0.01);
  // drive the elbow into its upper limit (0 rad) and beyond
  command.setZero();
  command[4] = 1.0;
  robot.command_velocities(command);
  world.run_for(3.0);
  CHECK(robot.positions()[4] < 0.0 + 0.01);
  CHECK(robot.positions()[4] > -0.05);
}

TEST_CASE("mimic joints of an active joint follow it", "[sim]") {
  sim::World world;
  sim::RobotOptions o = arm_options();
  o.locked_positions.erase("r_gripper_l_finger_joint");
  o.active_joints.push_back("r_gripper_l_finger_joint");
  sim::Robot robot(world, test_support::pr2(), o);
  Eigen::VectorXd command = Eigen::VectorXd::Zero(9);
  command[8] = 0.2;
  robot.command_velocities(command);
  world.run_for(1.0);
  const double master = robot.positions()[8];
  CHECK(master > 0.1);
  // the right finger turns the other way about its own axis: the fingers stay mirror images
  const Eigen::Isometry3d palm = robot.world_T_link("r_gripper_palm_link");
  const Vector3d l = palm.inverse() * robot.world_T_link("r_gripper_l_finger_tip_link").translation();
  const Vector3d r = palm.inverse() * robot.world_T_link("r_gripper_r_finger_tip_link").translation();
  CHECK(l.x() == Approx(r.x()).margin(2e-3));
  CHECK(l.y() == Approx(-r.y()).margin(2e-3));
}

TEST_CASE("grains settle and stay in a bowl", "[sim][materials]") {
  for (bool as_pieces : {false, true}) {
    sim::World world;
    const BowlWithGrains scene(world, 60, as_pieces);
    world.run_for(3.0);
    auto inside = [&](const Vector3d& p) {
      const Vector3d local = p - scene.origin;
      return local.z() > 0 && local.z() < scene.bowl.depth + 0.016 &&
             local.head<2>().norm() < scene.bowl.inner_radius(local.z()) + 2e-3;  // pieces: a 16-gon
    };
    const std::string kind = as_pieces ? "convex pieces" : "triangle mesh";
    INFO(kind);
    CHECK(scene.grains.count_where(inside) == 60);
    double fastest = 0;
    for (const btRigidBody* b : scene.grains.bodies()) fastest = std::max(fastest, double(b->getLinearVelocity().length()));
    CHECK(fastest < 0.02);
  }
}

TEST_CASE("grains at rest away from a moving body freeze, and wake when it comes to them", "[sim][materials]") {
  struct Outcome {
    int frozen_settled = 0, frozen_end = 0, inside = 0;
    double moved_most = 0, frozen_moved_most = 0;
    std::vector<Vector3d> end;
  };
  auto run = [] {
    sim::World world;
    BowlWithGrains scene(world, 60, false, 0.02);
    // a pusher 5 cm wide, held 30 cm above the bowl, then lowered into the grains at 5 cm/s
    btRigidBody* pusher = world.add_box("pusher", Vector3d(0.025, 0.025, 0.01), 0.0, at(scene.origin + Vector3d(0.03, 0, 0.3)));
    pusher->setCollisionFlags(pusher->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    auto step = [&] {
      scene.grains.freeze_at_rest(world, {sim::bounding_box(pusher)});
      world.step();
    };
    while (world.time() < 3.0) step();
    Outcome o;
    o.frozen_settled = scene.grains.frozen_count();
    const std::vector<Vector3d> settled = scene.grains.positions();
    std::vector<bool> frozen_then(settled.size());
    for (std::size_t i = 0; i < settled.size(); ++i) frozen_then[i] = scene.grains.bodies()[i]->isStaticObject();
    while (world.time() < 4.0) step();  // the pusher still far: nothing frozen moves
    const std::vector<Vector3d> later = scene.grains.positions();
    for (std::size_t i = 0; i < settled.size(); ++i)
      if (frozen_then[i]) o.frozen_moved_most = std::max(o.frozen_moved_most, (later[i] - settled[i]).norm());
    for (double z = 0.3; z > 0.02; z -= 0.05 * world.dt()) {
      btTransform T = pusher->getWorldTransform();
      T.setOrigin(sim::to_bt(Vector3d(scene.origin + Vector3d(0.03, 0, z))));
      pusher->setWorldTransform(T);
      step();
    }
    o.frozen_end = scene.grains.frozen_count();
    o.end = scene.grains.positions();
    for (std::size_t i = 0; i < settled.size(); ++i) o.moved_most = std::max(o.moved_most, (o.end[i] - settled[i]).norm());
    o.inside = scene.grains.count_where([&](const Vector3d& p) { return (p - scene.origin).head<2>().norm() < scene.bowl.rim_radius + 0.01; });
    return o;
  };
  const Outcome a = run();
  CHECK(a.frozen_settled >= 50);  // at rest in the bowl, far from the pusher above
  CHECK(a.frozen_end < a.frozen_settled);  // the pusher woke those it came near
  CHECK(a.moved_most > 0.01);  // and pushed them aside
  CHECK(a.frozen_moved_most == 0.0);  // a frozen grain stays where it is
  CHECK(a.inside == 60);
  const Outcome b = run();
  CHECK(a.end == b.end);  // freezing and waking follow from the state alone
}

TEST_CASE("a frozen grain wakes when a body faster than the wake speed hits it, not when a slower one rolls over it",
          "[sim][materials]") {
  struct Outcome {
    int frozen_before = 0, frozen_after_slow = 0, frozen_after_fast = 0;
    double pebble_z = 0, pile_top = 0;
  };
  auto run = [](double wake_speed) {
    sim::World world;
    BowlWithGrains scene(world, 60, false, 0.02, wake_speed);
    auto step = [&] {
      scene.grains.freeze_at_rest(world, {});
      world.step();
    };
    while (world.time() < 3.0) step();
    Outcome o;
    o.frozen_before = scene.grains.frozen_count();
    const Vector3d* top = nullptr;
    const std::vector<Vector3d> settled = scene.grains.positions();
    for (const Vector3d& p : settled)
      if (top == nullptr || p.z() > top->z()) top = &p;
    o.pile_top = top->z();
    // laid on the highest grain and driven across the pile's top at 5 cm/s for 0.4 s
    btRigidBody* slow = world.add_sphere("pebble", 0.008, 0.001, at(*top + Vector3d(-0.01, 0, 0.0161)), {0.4});
    slow->forceActivationState(DISABLE_DEACTIVATION);
    for (int s = 0; s < 200; ++s) {
      const btVector3 v = slow->getLinearVelocity();
      slow->setLinearVelocity(btVector3(0.05, 0, std::min(v.z(), btScalar(0))));
      step();
    }
    o.frozen_after_slow = scene.grains.frozen_count();
    o.pebble_z = sim::to_eigen(slow->getWorldTransform().getOrigin()).z();
    // dropped from 10 cm: it hits at 1.4 m/s
    btRigidBody* fast = world.add_sphere("pebble", 0.008, 0.001, at(scene.origin + Vector3d(0, 0, 0.15)), {0.4});
    fast->forceActivationState(DISABLE_DEACTIVATION);
    for (int s = 0; s < 250; ++s) step();
    o.frozen_after_fast = scene.grains.frozen_count();
    return o;
  };
  const Outcome a = run(0.1);
  INFO("frozen " << a.frozen_before << ", after the slow pebble " << a.frozen_after_slow << ", after the fast " << a.frozen_after_fast);
  CHECK(a.frozen_before >= 50);
  CHECK(a.frozen_after_slow == a.frozen_before);  // it rolled over frozen grains, waking none
  CHECK(a.pebble_z > a.pile_top - 0.016);  // on the pile, not through it
  CHECK(a.frozen_after_fast < a.frozen_after_slow);  // the fast one woke those it hit
  const Outcome b = run(0.0);  // the wake speed is the rest speed: the slow pebble wakes those it touches
  CHECK(b.frozen_before == a.frozen_before);
  CHECK(b.frozen_after_slow < b.frozen_before);
}

TEST_CASE("grains poured onto a bed rest on it, none passing below its top", "[sim][materials]") {
  sim::World world;
  const double inner = 0.06, top = 0.08;
  const tooluse::TriangleMesh pot = tooluse::make_vessel({{0, 0}, {inner, 0}, {inner, 0.15}}, 0.003, 48);
  const Vector3d origin = world.options().table_top_centre;
  world.add_static_mesh("pot", pot, at(origin));
  const tooluse::TriangleMesh placed = tooluse::transformed(pot, Eigen::Affine3d(Eigen::Translation3d(origin)));
  const tooluse::HeightMap map = tooluse::height_map(placed, 0.004);
  const tooluse::Pool below = tooluse::pool_up_to(map, origin.z() + top);
  const sim::GrainsOptions options = BowlWithGrains::options(80, 0.0, 0.0);
  const sim::GrainBed bed(world, tooluse::lattice_over(map, below, 1.8 * options.radius, options.radius), origin.z() + top, options);
  const sim::Grains grains(world, origin + Vector3d(0, 0, 0.16), 0.7 * inner, options);
  world.run_for(2.5);
  CHECK(bed.count() > 30);
  for (const Vector3d& p : bed.positions()) CHECK(p.z() == Approx(origin.z() + top - options.radius).margin(1e-12));  // static
  double lowest = std::numeric_limits<double>::infinity();
  for (const Vector3d& p : grains.positions()) lowest = std::min(lowest, p.z() - origin.z());
  CHECK(lowest > top - options.radius);  // through the layer it would be two radii lower
  CHECK(lowest < top + 2 * options.radius);  // and it did fall onto it
  CHECK_THROWS_WITH(sim::GrainBed(world, {Eigen::Vector2d(std::nan(""), 0)}, top, options), Contains("not finite"));
}

TEST_CASE("butter comes off above its breaking force and not below", "[sim][materials]") {
  for (double force : {3.0, 8.0}) {
    sim::WorldOptions options;
    options.table = false;
    sim::World world(options);
    btRigidBody* tool = world.add_box("tool", Vector3d(0.05, 0.03, 0.002), 0.0, at(Vector3d(0, 0, 1)));
    sim::Butter butter(world, tool, at(Vector3d(0, 0, 1 - 0.002 - 0.005)));
    while (world.time() < 1.5) {
      butter.update(world);
      if (world.time() > 1.1) butter.body()->applyCentralForce(btVector3(0, 0, -force));
      world.step();
    }
    INFO("force " << force);
    CHECK(butter.attached() == (force < 5.0));
    if (force > 5.0) CHECK(butter.position().z() < 0.9);  // it fell
  }
}

TEST_CASE("the block breaks where the blade passes and only there", "[sim][materials]") {
  sim::World world;
  const Vector3d bottom = world.options().table_top_centre;
  sim::BlockOptions options;
  const bool sleeping = GENERATE(false, true);
  if (sleeping) options.rest_speed = 0.005;
  sim::CuttableBlock block(world, bottom, options);
  const Vector3d plane_point = bottom, plane_normal = Vector3d::UnitX();
  const int across_before = block.glue_across(plane_point, plane_normal);
  REQUIRE(across_before == 16);  // 8 rows x 2 layers
  world.run_for(sleeping ? 2.5 : 0.2);  // settle; Bullet puts an island to sleep after 2 s at rest
  const auto asleep = std::count_if(block.spheres().begin(), block.spheres().end(), [](const btRigidBody* b) { return !b->isActive(); });
  CHECK(asleep == (sleeping ? block.sphere_count() : 0));
  btRigidBody* blade = world.add_box("blade", Vector3d(0.001, 0.12, 0.04), 0.0, at(bottom + Vector3d(0, 0, 0.1)));
  blade->setCollisionFlags(blade->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  // down at 5 cm/s until the blade's edge is 1 mm above the table
  for (double z = bottom.z() + 0.1; z > bottom.z() + 0.04 + 0.001; z -= 0.05 * world.dt()) {
    btTransform T = blade->getWorldTransform();
    T.setOrigin(btVector3(bottom.x(), bottom.y(), z));
    blade->setWorldTransform(T);
    world.step();
  }
  const sim::Metric cut = block.cut(plane_point, plane_normal);
  CHECK(cut.success);
  CHECK(block.groups() >= 2);
  const int broken_elsewhere = block.glue_count() - across_before - block.intact_glue();
  CHECK(broken_elsewhere <= block.glue_count() / 20);
}

TEST_CASE("two identical runs give identical states", "[sim][determinism]") {
  auto run = [] {
    sim::World world;
    sim::Robot robot(world, test_support::pr2(), arm_options());
    const BowlWithGrains scene(world, 30, true);
    const sim::Grains& grains = scene.grains;
    sim::Recorder recorder(50.0);
    Eigen::VectorXd command = Eigen::VectorXd::Zero(8);
    for (int tick = 0; tick < 100; ++tick) {
      command[2] = 0.3 * std::sin(0.05 * tick);
      command[4] = 0.2 * std::cos(0.07 * tick);
      robot.command_velocities(command);
      world.run_for(0.01);
      recorder.offer(world.time(), robot.positions(), robot.world_T_link("r_gripper_tool_frame"), grains.positions());
    }
    return recorder.frames();
  };
  const auto a = run();
  const auto b = run();
  REQUIRE(a.size() == 50);  // 1 s at 50 Hz
  REQUIRE(a.size() == b.size());
  CHECK(a == b);
  CHECK(!(a.front() == a.back()));  // the runs did move
}

TEST_CASE("bodies from meshes get their mass and inertia from the mesh", "[sim]") {
  // a closed box mesh, 10 x 6 x 2 cm, its corner at the origin
  tooluse::TriangleMesh box;
  box.vertices.resize(3, 8);
  for (int i = 0; i < 8; ++i) box.vertices.col(i) = Vector3d((i & 1) * 0.10, ((i >> 1) & 1) * 0.06, ((i >> 2) & 1) * 0.02);
  const int faces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                            {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};  // outward
  box.faces.resize(3, 12);
  for (int f = 0; f < 12; ++f) box.faces.col(f) = Eigen::Vector3i(faces[f][0], faces[f][1], faces[f][2]);
  const double density = 700;  // wood
  const tooluse::MassProperties m = tooluse::mass_properties(box, density);
  const double mass = density * 0.10 * 0.06 * 0.02;
  CHECK(m.volume == Approx(0.10 * 0.06 * 0.02));
  CHECK(m.mass == Approx(mass));
  CHECK((m.centre - Vector3d(0.05, 0.03, 0.01)).norm() < 1e-12);
  CHECK(m.inertia(0, 0) == Approx(mass / 12 * (0.06 * 0.06 + 0.02 * 0.02)));
  CHECK(m.inertia(2, 2) == Approx(mass / 12 * (0.10 * 0.10 + 0.06 * 0.06)));
  CHECK(std::abs(m.inertia(0, 1)) < 1e-12);
  sim::WorldOptions o;
  o.table = false;
  sim::World world(o);
  btRigidBody* body = world.add_mesh_body("block", box, density, at(Vector3d(0, 0, 1)));
  CHECK(world.body_name(body) == "block");
  CHECK(1.0 / body->getInvMass() == Approx(mass));
  // the body's frame is at the centre of mass, the mesh frame at the corner
  CHECK((sim::to_eigen(body->getWorldTransform().getOrigin()) - Vector3d(0.05, 0.03, 1.01)).norm() < 1e-12);
  world.run_for(0.1);  // it falls as a whole
  CHECK(body->getWorldTransform().getOrigin().z() < 1.0);
}

TEST_CASE("hulls and compound pieces are boxed by their vertices and the world's margin", "[sim]") {
  // a 1 cm cube of vertices: Bullet's broadphase and its triangle queries use these boxes, so
  // a box grown by anything but the margin makes every nearby triangle a test
  sim::WorldOptions o;
  o.table = false;
  sim::World world(o);
  tooluse::Points3 cube(3, 8);
  for (int i = 0; i < 8; ++i) cube.col(i) = Vector3d((i & 1) * 0.01, ((i >> 1) & 1) * 0.01, ((i >> 2) & 1) * 0.01);
  tooluse::TriangleMesh mesh;
  mesh.vertices = cube;
  mesh.faces = Eigen::Matrix3Xi::Zero(3, 1);
  const Vector3d lo = Vector3d::Constant(-o.collision_margin), hi = Vector3d::Constant(0.01 + o.collision_margin);
  auto expect_box = [&](const btCollisionObject* object, const Vector3d& offset) {
    const Eigen::AlignedBox3d box = sim::bounding_box(object);
    // a hull's box takes in its margin once more than the support mapping needs
    CHECK((box.min() - (offset + lo)).cwiseAbs().maxCoeff() <= o.collision_margin + 1e-9);
    CHECK((box.max() - (offset + hi)).cwiseAbs().maxCoeff() <= o.collision_margin + 1e-9);
  };
  expect_box(world.add_convex_hull("hull", mesh, 0.1, at(Vector3d(0, 0, 1))), Vector3d(0, 0, 1));
  expect_box(world.add_compound("pieces", {cube}, 0.1, at(Vector3d(1, 0, 1))), Vector3d(1, 0, 1));
}

TEST_CASE("bad meshes and bad robot options give clear errors", "[sim]") {
  sim::World world;
  tooluse::TriangleMesh empty;
  CHECK_THROWS_WITH(world.add_convex_hull("x", empty, 1.0, at(Vector3d::Zero())), Contains("empty"));
  tooluse::TriangleMesh bowl = tooluse::make_bowl({});
  tooluse::TriangleMesh huge = bowl;
  huge.vertices *= 1000.0;
  CHECK_THROWS_WITH(world.add_static_mesh("bowl", huge, at(Vector3d::Zero())), Contains("millimetres"));
  tooluse::TriangleMesh nan = bowl;
  nan.vertices(1, 3) = std::nan("");
  CHECK_THROWS_WITH(world.add_static_mesh("bowl", nan, at(Vector3d::Zero())), Contains("non-finite"));
  tooluse::TriangleMesh bad_faces = bowl;
  bad_faces.faces(0, 0) = 100000;
  CHECK_THROWS_WITH(world.add_static_mesh("bowl", bad_faces, at(Vector3d::Zero())), Contains("index"));
  sim::RobotOptions o = arm_options();
  o.active_joints.push_back("r_gripper_r_finger_joint");
  CHECK_THROWS_WITH(sim::Robot(world, test_support::pr2(), o), Contains("mimic"));
  o = arm_options();
  o.locked_positions["r_elbow_flex_joint"] = 0.0;
  CHECK_THROWS_WITH(sim::Robot(world, test_support::pr2(), o), Contains("both active and locked"));
  CHECK_THROWS_WITH(sim::World(sim::WorldOptions{0.0}), Contains("time step"));
}
