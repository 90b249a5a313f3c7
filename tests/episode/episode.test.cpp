// Skills end to end on the bundled defaults: perception, the PR2 in Bullet, the material's own
// success measure; and the refusals that must come with a reason instead of a run.
#include <cmath>
#include <limits>
#include <numbers>

#include "tooluse/episode/json.hpp"
#include "tooluse/episode/rehearsal.hpp"
#include "tooluse/episode/settings.hpp"
#include "tooluse/episode/episode.hpp"
#include "tooluse/kinematics/urdf.hpp"
#include "tooluse/perception/pipeline.hpp"
#include "tooluse/robots/pr2.hpp"
#include "tooluse/skills/cut.hpp"
#include "tooluse/skills/scoop.hpp"
#include "tooluse/skills/scrape.hpp"
#include "tooluse/skills/skill.hpp"
#undef CHECK
#include <catch2/catch.hpp>
#include <optional>

using namespace tooluse;

namespace {
episode::EpisodeResult scrape_default(std::uint64_t seed) {
  const auto scene = episode::default_scene(Task::scrape);
  episode::EpisodeOptions options;
  options.seed = seed;
  return episode::run_episode(Task::scrape, episode::kitchen_tool_object(scene.tool), episode::kitchen_container_object(scene.container), options);
}

/// The bundled PR2's right arm, base to tool frame, at a pose away from its joint limits.
kinematics::Chain right_arm() {
  return kinematics::Chain::build(kinematics::parse_urdf(robots::pr2_urdf), "base_link", "r_gripper_tool_frame");
}
Eigen::Matrix<double, 8, 1> arm_pose() { return (Eigen::Matrix<double, 8, 1>() << 0.2, -0.5, 0.1, -1.4, -1.2, 0.0, -0.6, 0.0).finished(); }
}  // namespace

TEST_CASE("a typed phase sequence drives the arm through its goals in order", "[skills]") {
  const auto chain = right_arm();
  Eigen::Matrix<double, 8, 1> q = arm_pose();
  kinematics::ChainData<double, 8> fk(chain);
  kinematics::forward_kinematics(chain, q, fk);
  expr::Parameters parameters;
  const Eigen::Vector3d p0 = fk.tip.world_p, p1 = p0 + Eigen::Vector3d(0.05, 0.0, -0.08), p2 = p1 + Eigen::Vector3d(0.0, -0.06, 0.0);
  const Eigen::Matrix3d R = fk.tip.world_R;
  skills::PhaseGoals g1{parameters.vector("a", p1), parameters.rotation("Ra", R)}, g2{parameters.vector("b", p2), parameters.rotation("Rb", R)};
  const skills::GoalTolerances tol{.position = 0.003};
  auto a = skills::goal_phase<8>(chain, parameters, "first", "r_gripper_tool_frame", Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), g1, tol, {});
  auto b = skills::goal_phase<8>(chain, parameters, "second", "r_gripper_tool_frame", Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), g2, tol, {});
  static_assert(std::remove_reference_t<decltype(a.controller())>::qp_rows == 6, "a goal phase is three position rows and three rotation rows");
  control::PhaseSequence<8, decltype(a), decltype(b)> sequence(std::move(a), std::move(b));
  control::PhaseInput<8> in;
  control::PhaseOutput<8> out;
  in.q = q;
  in.q_dot_measured.setZero();
  std::vector<Eigen::Vector3d> ends;
  int phase = 0;
  while (sequence.update(in, out) == control::RunnerStatus::running && in.time < 30) {
    if (sequence.current_phase() != phase) {
      kinematics::forward_kinematics(chain, in.q, fk);
      ends.push_back(fk.tip.world_p);
      phase = sequence.current_phase();
    }
    REQUIRE(out.command.allFinite());
    in.q_dot_measured = out.command;
    in.q += 0.01 * out.command;
    in.time += 0.01;
  }
  kinematics::forward_kinematics(chain, in.q, fk);
  ends.push_back(fk.tip.world_p);
  REQUIRE(sequence.status() == control::RunnerStatus::finished);
  REQUIRE(ends.size() == 2);
  // each phase ends inside its dead band (per component), give or take the last ticks of motion
  CHECK((ends[0] - p1).cwiseAbs().maxCoeff() < tol.position + 0.002);
  CHECK((ends[1] - p2).cwiseAbs().maxCoeff() < tol.position + 0.002);
  CHECK(sequence.log()[0].name == "first");
  CHECK(sequence.log()[1].start_time >= sequence.log()[0].end_time);
  CHECK(control::reached_goal(sequence.log()[1].end));
}

TEST_CASE("a goal phase's capped position gain bounds the tool's speed and reaches the goal sooner", "[skills]") {
  const auto chain = right_arm();
  const Eigen::Matrix<double, 8, 1> q0 = arm_pose();
  kinematics::ChainData<double, 8> fk(chain);
  kinematics::forward_kinematics(chain, q0, fk);
  // a goal that no joint nears its limit on the way to (there the limit's own gain sets the pace)
  const Eigen::Vector3d start = fk.tip.world_p, goal = start + Eigen::Vector3d(0.10, 0.0, -0.10);
  const Eigen::Matrix3d R = fk.tip.world_R;
  // a perfect velocity-controlled arm at 100 Hz: the time to the dead band and the fastest the tool moved
  auto reach = [&](const skills::GoalTolerances& tol) {
    expr::Parameters parameters;
    skills::PhaseGoals g{parameters.vector("goal", goal), parameters.rotation("R", R)};
    auto phase = skills::goal_phase<8>(chain, parameters, "reach", "r_gripper_tool_frame", Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), g, tol, {});
    control::PhaseInput<8> in;
    control::PhaseOutput<8> out;
    in.q = q0;
    in.q_dot_measured.setZero();
    double fastest = 0;
    Eigen::Vector3d p = start;
    while (phase.update(in, out) == control::PhaseEnd::running && in.time < 30) {
      in.q_dot_measured = out.command;
      in.q += 0.01 * out.command;
      in.time += 0.01;
      kinematics::forward_kinematics(chain, in.q, fk);
      fastest = std::max(fastest, (fk.tip.world_p - p).norm() / 0.01);
      p = fk.tip.world_p;
    }
    return std::pair{in.time, fastest};
  };
  const auto [t_unit, v_unit] = reach({.position = 0.003});
  const auto [t_capped, v_capped] = reach({.position = 0.003, .position_gain = 3.0, .position_step = 0.05});
  INFO("unit gain: " << t_unit << " s, at most " << v_unit << " m/s; gain 3 capped at 5 cm: " << t_capped << " s, at most " << v_capped << " m/s");
  CHECK(v_capped <= 3.0 * 0.05 * 1.05);  // the cap: gain times step, a few percent for the curved path
  CHECK(v_capped > 0.5 * 3.0 * 0.05);    // and it is used
  CHECK(t_capped < 0.7 * t_unit);
}

TEST_CASE("scraping with the bundled spatula puts the butter into the bowl", "[skills][sim]") {
  const auto r = scrape_default(0);
  INFO(r.reason);
  for (const auto& p : r.phases) INFO(p.name << ": " << p.reason);
  REQUIRE(r.phases.size() == 3);
  CHECK(r.phases[1].reason == "contact");  // the heel came down onto the rim
  CHECK(r.metric.value == 1.0);            // the butter is off the tool and inside the bowl
  CHECK(r.success);
  REQUIRE_FALSE(r.trajectory.empty());
  for (const auto& f : r.trajectory) REQUIRE(f.q.allFinite());
}

TEST_CASE("cutting with the bundled chef's knife separates the block along the blade's path", "[skills][sim]") {
  const auto scene = episode::default_scene(Task::cut);
  const auto r = episode::run_episode(Task::cut, episode::kitchen_tool_object(scene.tool), std::nullopt);
  INFO(r.reason);
  REQUIRE(r.phases.size() == 3);
  CHECK(r.phases[1].reason == "contact");  // the table stopped the blade
  CHECK(r.metric.value == 0.0);            // no glue joint left across the blade's plane
  CHECK(r.success);
}

TEST_CASE("a table knife shallower than the block cuts it tip-down", "[skills][sim]") {
  // 18 mm of blade for a 32 mm block: flat, its handle would rest on the block
  skills::CutScene scene;
  scene.height = 0.032;
  scene.blade_depth = 0.018;
  const skills::CutParameters p;
  const double pitch = skills::cut_pitch(scene, 0.12, p);
  CHECK(0.12 * std::sin(pitch) == Approx(scene.height + p.handle_clearance));  // the blade's back end clears the top
  scene.blade_depth = 0.05;
  CHECK(skills::cut_pitch(scene, 0.12, p) == 0.0);  // a chef's knife goes down flat
  scene.blade_depth = 0.018;
  CHECK_THROWS_WITH(skills::cut_pitch(scene, 0.04, p), Catch::Contains("cannot reach through"));

  const auto r = episode::run_episode(Task::cut, episode::kitchen_tool_object("table_knife"), std::nullopt);
  INFO(r.reason);
  REQUIRE(r.phases.size() == 3);
  CHECK(r.phases[1].reason == "contact");  // the table stopped the tip
  // the blade pointed down along the cut while it went through
  const Eigen::Vector3d blade_world = r.snapshots[1].world_T_tool.linear() * r.tool_features.blade_direction.value;
  CHECK(blade_world.z() < -std::sin(10.0 * std::numbers::pi / 180));
  CHECK(r.metric.value == 0.0);  // every joint across the blade's plane at rest is broken
  CHECK(r.success);
}

TEST_CASE("a spatula wider than a mug's opening scrapes over it flat", "[skills][sim]") {
  perception::Rim rim;
  rim.a = rim.b = 0.04;  // the mug's
  const skills::ScrapeParameters p;
  CHECK(skills::scrape_tilt(rim, 0.10, 0.08, p) == p.flat_tilt);
  rim.a = rim.b = 0.08;  // the bowl's: the tilted head fits
  CHECK(skills::scrape_tilt(rim, 0.10, 0.08, p) == p.tilt);
  CHECK(skills::scrape_tilt(rim, 0.10, 0.0, p) == p.tilt);  // the head's width unknown
  // a 20 cm blade over a plate 2 cm deep: tilted so that its tip, the heel on the rim, is on the bottom
  rim.a = rim.b = 0.12;
  const double plate_tilt = skills::scrape_tilt(rim, 0.20, 0.04, p, 0.02);
  CHECK(0.20 * std::sin(plate_tilt) == Approx(0.02));
  CHECK(skills::scrape_tilt(rim, 0.10, 0.04, p, 0.10) == p.tilt);  // a bowl deep enough for the tilt

  const auto r = episode::run_episode(Task::scrape, episode::kitchen_tool_object("spatula_flat"), episode::kitchen_container_object("mug"));
  INFO(r.reason);
  REQUIRE(r.phases.size() == 3);
  // the face lay level on the rim
  const Eigen::Vector3d face_world = r.snapshots[1].world_T_tool.linear() * r.tool_features.face_normal.value;
  CHECK(std::abs(face_world.z()) > std::cos(8.0 * std::numbers::pi / 180));
  CHECK(r.metric.value == 1.0);
  CHECK(r.success);
}

TEST_CASE("scooping with the bundled ladle lifts grains out of the bowl", "[skills][sim]") {
  const auto scene = episode::default_scene(Task::scoop);
  const auto r = episode::run_episode(Task::scoop, episode::kitchen_tool_object(scene.tool), episode::kitchen_container_object(scene.container));
  INFO(r.reason);
  REQUIRE(r.phases.size() == 4);
  for (const auto& p : r.phases) CHECK(p.reached);
  // grains counted by the simulation above the rim after the lift and the settling second
  CHECK(r.metric.value >= r.metric.threshold);
  CHECK(r.success);
  REQUIRE(r.snapshots.size() == 5);  // one per phase, one settled
  // the bowl (radius 5 cm at the bottom, 8 cm at the rim, 6 cm deep) filled to the default
  // fraction of its depth: a frustum's volume, poured loose (58 %), in 8 mm grains
  const episode::EpisodeOptions o;
  const double level = o.grains_fill * 0.06, r_level = 0.05 + 0.03 * level / 0.06;
  const double volume = std::numbers::pi * level / 3 * (0.05 * 0.05 + 0.05 * r_level + r_level * r_level);
  const double grains = 0.58 * volume / (4.0 / 3.0 * std::numbers::pi * std::pow(o.grains.radius, 3));
  CHECK(r.grains_poured == Approx(grains).epsilon(0.08));
  CHECK(r.grains_settled_in >= r.grains_poured * 19 / 20);  // a wide mouth: the pour lands in it
  CHECK(r.snapshots.back().material.size() == static_cast<std::size_t>(r.grains_poured));
}

TEST_CASE("the same seed gives the same episode and the same JSON", "[skills][sim][determinism]") {
  const auto a = scrape_default(3), b = scrape_default(3);
  REQUIRE(a.trajectory.size() == b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) REQUIRE(a.trajectory[i] == b.trajectory[i]);
  CHECK(a.goal_distances == b.goal_distances);
  nlohmann::json ja = a, jb = b;
  for (auto* j : {&ja, &jb})  // the only wall-clock fields
    for (const char* wall : {"wall_time_s", "perception_ms", "rehearsal_ms", "physics_ms"}) j->erase(wall);
  CHECK(ja.dump() == jb.dump());
  // the record reads back into the fields it holds, and writes again to the same text
  const auto back = nlohmann::json::parse(nlohmann::json(a).dump()).get<episode::EpisodeResult>();
  CHECK(back.success == a.success);
  CHECK(back.metric.value == a.metric.value);
  REQUIRE(back.phases.size() == a.phases.size());
  CHECK(back.phases.back().final_distance == a.phases.back().final_distance);
  CHECK(nlohmann::json(back).dump() == nlohmann::json(a).dump());
}

TEST_CASE("a tool with no part for the task, or a container too shallow, is refused with the reason", "[skills][sim]") {
  SECTION("a spoon cannot cut") {
    const auto r = episode::run_episode(Task::cut, episode::kitchen_tool_object("spoon"), std::nullopt);
    CHECK_FALSE(r.success);
    CHECK(r.reason.find("no part usable to cut") != std::string::npos);
    CHECK(r.trajectory.empty());  // nothing was run
  }
  SECTION("a tray 1.5 cm deep is too shallow to scoop from") {
    episode::EpisodeObject tray{"tray", make_vessel({{0, 0}, {0.10, 0}, {0.11, 0.015}}, 0.004, 48), std::nullopt, std::nullopt};
    const auto r = episode::run_episode(Task::scoop, episode::kitchen_tool_object("ladle"), tray);
    CHECK_FALSE(r.success);
    CHECK(r.reason.find("too shallow") != std::string::npos);
  }
  SECTION("a scoop needs a container") {
    const auto r = episode::run_episode(Task::scoop, episode::kitchen_tool_object("ladle"), std::nullopt);
    CHECK(r.reason.find("needs a container") != std::string::npos);
  }
  SECTION("a collision cell that is not a length is refused before anything runs") {
    for (double cell : {0.0, -0.01, std::numeric_limits<double>::quiet_NaN(), 1.0}) {
      episode::EpisodeOptions o;
      o.tool_collision_cell = cell;
      const auto r = episode::run_episode(Task::scrape, episode::kitchen_tool_object("spatula_flat"), episode::kitchen_container_object("bowl"), o);
      CHECK_FALSE(r.success);
      CHECK(r.reason.find("tool_collision_cell") != std::string::npos);
      CHECK(r.trajectory.empty());
    }
  }
  SECTION("a setting out of range is refused with its range, the same from C++ and by name") {
    episode::EpisodeOptions o;
    o.base_advance = 0.4;
    const auto r = episode::run_episode(Task::cut, episode::kitchen_tool_object("chef_knife"), std::nullopt, o);
    CHECK_FALSE(r.success);
    CHECK_THAT(r.reason, Catch::Contains("episode.base_advance") && Catch::Contains("[0.000000, 0.300000]"));
    episode::EpisodeOptions by_name;
    try {
      episode::set_episode_option(by_name, "episode.base_advance=0.4");
      FAIL("an out-of-range value was accepted");
    } catch (const Error& e) {
      CHECK(std::string(e.what()) == r.reason);
    }
  }
}

namespace {
/// A bundled tool scanned from six views, perceived for the task and placed in the gripper at
/// its perceived grasp, as the episode holds it.
skills::ToolInHand scanned_in_hand(const std::string& name, Task task) {
  const TriangleMesh mesh = episode::kitchen_tool_object(name).mesh;
  const auto seen = perception::perceive_tool(scan_mesh(mesh, ScanPlan{}.turntable(mesh), DepthCamera{}, 0).points, task);
  REQUIRE(seen.features.usable);
  skills::ToolInHand held;
  held.features = seen.features;
  held.link_T_tool = skills::gripper_T_tool_from_grasp(seen.features);
  return held;
}
}  // namespace

TEST_CASE("a shallow bowl is turned and lifted no further from level than its depth allows", "[skills]") {
  const auto robot = kinematics::parse_urdf(robots::pr2_urdf);
  const auto chain = kinematics::Chain::build(robot, "base_link", "r_gripper_tool_frame");
  const skills::ToolInHand held = scanned_in_hand("ladle", Task::scoop);
  skills::ScoopScene scene;
  scene.rim.centre = Eigen::Vector3d(0.6, -0.2, 0.75);
  scene.rim.a = scene.rim.b = 0.1;
  scene.depth = 0.08;
  scene.head_depth = 0.03;
  const skills::ScoopParameters p;
  const double length = skills::head_length(held.features);
  REQUIRE(length > 0.05);
  // the tool's axis below horizontal (tip down), and the opening's angle from vertical
  auto pitch_down = [](const skills::Goal& g) { return std::asin(-g.goal_R.col(0).z()); };
  auto opening_tilt = [](const skills::Goal& g) { return std::acos(std::clamp(g.goal_R.col(2).z(), -1.0, 1.0)); };
  for (const double bowl : {0.0, 0.0355, 0.003}) {
    INFO("bowl depth " << bowl);
    scene.bowl_depth = bowl;
    const auto skill = skills::make_scoop<8>(chain, held, scene, p);
    REQUIRE(skill.goals.size() == 4);
    for (int k : {2, 3}) {  // the turn and the lift
      const auto& g = skill.goals[static_cast<std::size_t>(k)];
      INFO(g.phase);
      CHECK(pitch_down(g) > 0);
      CHECK(opening_tilt(g) == Approx(pitch_down(g)).margin(1e-9));
      if (bowl == 0.003)  // tilted, the far lip drops by the hollow's depth over the head's length
        CHECK(std::tan(pitch_down(g)) * length == Approx(bowl).margin(1e-9));
      else  // unknown depth, or a ladle deep enough: the 20° that lets the handle clear the rim
        CHECK(pitch_down(g) == Approx(-p.scoop_pitch).margin(1e-9));
    }
  }
  // contents seen: the bowl goes `immersion` below their surface, never deeper than the bottom allows
  scene.bowl_depth = 0;
  const double bottom_limited = scene.depth - p.bottom_clearance - 0.5 * scene.head_depth;
  auto insert_depth = [&](std::optional<double> contents) {
    scene.contents_depth = contents;
    return scene.rim.centre.z() - skills::make_scoop<8>(chain, held, scene, p).goals[1].target.z();
  };
  CHECK(insert_depth(std::nullopt) == Approx(bottom_limited).margin(1e-12));
  CHECK(insert_depth(0.01) == Approx(0.01 + p.immersion).margin(1e-12));
  CHECK(insert_depth(-0.02) == Approx(p.immersion).margin(1e-12));  // heaped above the rim: from the rim
  CHECK(insert_depth(0.07) == Approx(bottom_limited).margin(1e-12));
}

TEST_CASE("in a narrow container the turned head stops with its tip clear of the far rim and lifts straight up", "[skills]") {
  const auto robot = kinematics::parse_urdf(robots::pr2_urdf);
  const auto chain = kinematics::Chain::build(robot, "base_link", "r_gripper_tool_frame");
  const skills::ToolInHand held = scanned_in_hand("spoon", Task::scoop);
  const auto& f = held.features;
  const double tip_ahead = std::abs((f.tip.value - f.action_centre.value).dot(f.major_axis.value));
  const double heel_behind = std::abs((f.action_centre.value - f.heel.value).dot(f.major_axis.value));
  REQUIRE(tip_ahead > 0.02);
  REQUIRE(heel_behind > 0.02);
  skills::ScoopScene scene;
  scene.rim.centre = Eigen::Vector3d(0.6, -0.2, 0.75);
  scene.depth = 0.09;
  scene.head_depth = 0.02;
  scene.far_direction = Eigen::Vector3d(1, 0, 0);
  const skills::ScoopParameters p;
  // how far ahead of the rim centre, along the far direction, a goal puts the bowl and the tip
  auto ahead = [&](const Eigen::Vector3d& x) { return (x - scene.rim.centre).x(); };
  auto tip = [&](const skills::Goal& g) { return g.target + tip_ahead * g.goal_R.col(0); };
  auto heel = [&](const skills::Goal& g) { return g.target - heel_behind * g.goal_R.col(0); };

  // a wide bowl: the published sweep (half of it past the centre) and the lift 4 cm ahead
  scene.rim.a = scene.rim.b = 0.10;
  const auto wide = skills::make_scoop<8>(chain, held, scene, p);
  CHECK(ahead(wide.goals[1].target) == Approx(-0.5 * p.sweep).margin(1e-12));
  CHECK(ahead(wide.goals[2].target) == Approx(0.5 * p.sweep).margin(1e-12));
  CHECK(ahead(wide.goals[3].target) == Approx(p.lift.x()).margin(1e-12));
  CHECK(ahead(tip(wide.goals[2])) < scene.rim.a - p.wall_clearance);

  // mug-wide rims: the full sweep would put the tip into the far wall, and going in at its start
  // the heel into the near one
  for (const double radius : {0.048, 0.045}) {
    INFO("rim radius " << radius);
    scene.rim.a = scene.rim.b = radius;
    REQUIRE(0.5 * p.sweep + tip_ahead > scene.rim.a);
    const auto narrow = skills::make_scoop<8>(chain, held, scene, p);
    const auto& inserted = narrow.goals[1];
    const auto& turned = narrow.goals[2];
    CHECK(ahead(tip(turned)) == Approx(scene.rim.a - p.wall_clearance).margin(1e-9));
    CHECK(ahead(heel(inserted)) >= -(scene.rim.a - p.wall_clearance) - 1e-9);
    CHECK(ahead(tip(inserted)) <= scene.rim.a - p.wall_clearance + 1e-9);
    CHECK(ahead(turned.target) > ahead(inserted.target));  // the turn still moves forwards
    CHECK(ahead(narrow.goals[3].target) == Approx(ahead(turned.target)).margin(1e-12));  // and the lift goes straight up
    CHECK(narrow.goals[3].target.z() == Approx(wide.goals[3].target.z()).margin(1e-12));
  }
  // the rim that leaves the head `sweep` between going in and turning: its heel and tip as far
  // in from the rim as the wall clearance asks
  auto rim_leaving = [&](double sweep) {
    return p.wall_clearance + 0.5 * (sweep + std::cos(p.scoop_pitch) * tip_ahead + std::cos(p.insert_pitch) * heel_behind);
  };
  scene.rim.a = scene.rim.b = rim_leaving(1.5 * p.min_sweep);
  const auto just = skills::make_scoop<8>(chain, held, scene, p);
  CHECK(ahead(just.goals[2].target) - ahead(just.goals[1].target) == Approx(1.5 * p.min_sweep).margin(1e-9));
  // too narrow to leave the head `min_sweep` between the near and the far rim, or to turn it at
  // all: refused with the numbers
  for (const double radius : {rim_leaving(0.5 * p.min_sweep), 0.5 * tip_ahead}) {
    scene.rim.a = scene.rim.b = radius;
    CHECK_THROWS_WITH(skills::make_scoop<8>(chain, held, scene, p), Catch::Contains("too narrow for a head") && Catch::Contains("to sweep"));
  }
}

TEST_CASE("a skill rehearsed on a perfect arm says which phase is out of reach", "[skills]") {
  const auto robot = kinematics::parse_urdf(robots::pr2_urdf);
  const auto chain = kinematics::Chain::build(robot, "base_link", "r_gripper_tool_frame");
  const skills::ToolInHand held = scanned_in_hand("spatula_flat", Task::scrape);
  Eigen::Matrix<double, 8, 1> q;
  q << 0.2, -0.5, 0.1, -1.4, -1.2, 0.0, -0.6, 0.0;  // the episode's start
  auto rehearse = [&](const Eigen::Vector3d& rim_centre) {
    skills::ScrapeScene scene;
    scene.rim.centre = rim_centre;
    scene.rim.a = scene.rim.b = 0.08;
    return episode::out_of_reach<8>(skills::make_scrape<8>(chain, held, scene, Eigen::Vector3d(0.5, -0.2, 0.9)), q, 60.0, 0.05);
  };
  // a bowl on the table in front of the arm: every phase reached
  const auto near = rehearse(Eigen::Vector3d(0.65, -0.2, 0.70));
  CHECK_FALSE(near.has_value());
  // the same bowl 1.6 m away: the first phase already out of reach, with the distance it got to
  const auto far = rehearse(Eigen::Vector3d(1.6, -0.2, 0.70));
  REQUIRE(far.has_value());
  CHECK(far->phase == "above");
  CHECK_THAT(far->reason, Catch::Contains("out of the arm's reach") && Catch::Contains("its goal"));
}

TEST_CASE("a scrape puts the material over the aperture, never past the far rim, and aims onto the rim", "[skills]") {
  const auto robot = kinematics::parse_urdf(robots::pr2_urdf);
  const auto chain = kinematics::Chain::build(robot, "base_link", "r_gripper_tool_frame");
  const skills::ScrapeParameters p;
  for (const std::string name : {"spatula_flat", "chef_knife"}) {
    const skills::ToolInHand held = scanned_in_hand(name, Task::scrape);
    const auto& f = held.features;
    const double reach = std::abs((f.action_centre.value - f.heel.value).dot(f.major_axis.value));
    for (const double radius : {0.04, 0.12}) {
      skills::ScrapeScene scene;
      scene.rim.centre = Eigen::Vector3d(0.65, -0.2, 0.75);
      scene.rim.a = scene.rim.b = radius;
      const auto skill = skills::make_scrape<8>(chain, held, scene, Eigen::Vector3d(0.45, -0.2, 0.9));
      const skills::Goal& contact = skill.goals[1];
      INFO(name << " over a rim of radius " << radius << ", the material " << reach << " m from the heel");
      // the tool posed at the goal: its task frame at goal_R, the skill's tool point at the target
      const Eigen::Matrix3d root_R_link = contact.goal_R * held.link_R_task().transpose();
      const Eigen::Vector3d root_p_link = contact.target - root_R_link * skill.link_p_point;
      const Eigen::Vector3d material = root_R_link * held.link_p(f.action_centre.value) + root_p_link;
      const Eigen::Vector3d heel = root_R_link * held.link_p(f.heel.value) + root_p_link;
      const auto from_centre = [&](const Eigen::Vector3d& v) { return std::hypot(v.x() - 0.65, v.y() + 0.2); };
      // the point on the rim is the near rim point, a dead band below it
      CHECK(from_centre(contact.target) == Approx(radius).margin(1e-9));
      CHECK(contact.target.z() == Approx(0.75 - p.tolerances.position));
      if (reach * std::cos(skills::scrape_tilt(scene.rim, skills::head_length(f), 0, p)) <= radius) {
        // the tool crosses the rim where its heel is
        const Eigen::Vector3d link_axis = held.link_T_tool.linear() * f.major_axis.value;
        CHECK(std::abs((skill.link_p_point - held.link_p(f.heel.value)).dot(link_axis)) < 1e-9);
      } else {
        CHECK(from_centre(material) < 0.002);  // over the centre (the action centre lies off the axis by a little), the heel outside the rim
        CHECK(from_centre(heel) > radius);
      }
      CHECK(from_centre(material) < radius);
    }
  }
}

TEST_CASE("a container out of reach brings the base closer, then is refused saying how far it came", "[skills][sim]") {
  const auto tool = episode::kitchen_tool_object("spatula_flat");
  const auto bowl = episode::kitchen_container_object("bowl");
  episode::EpisodeOptions o;
  o.container_offset = {0.40, -0.20, 0};  // at the table's far edge, 1.35 m ahead
  o.max_base_advance = 0.10;
  const auto r = episode::run_episode(Task::scrape, tool, bowl, o);
  CHECK_FALSE(r.success);
  CHECK(r.out_of_reach);
  CHECK_THAT(r.reason, Catch::Contains("out of the arm's reach") && Catch::Contains("driven up to 0.100 m closer"));
  CHECK(r.base_advance == Approx(0.10));
  CHECK(r.trajectory.empty());  // refused before anything moved
  o.max_base_advance = 0;
  const auto stays = episode::run_episode(Task::scrape, tool, bowl, o);
  CHECK(stays.out_of_reach);
  CHECK(stays.base_advance == 0);
  CHECK(stays.reason.find("driven") == std::string::npos);
  // 1.23 m ahead: 13 cm beyond reach where the base stands; within it 10 cm closer, and the skill
  // runs one step beyond that (at the edge of reach the arm meets the bowl before its goal)
  o.container_offset = {0.28, -0.20, 0};
  o.max_base_advance = 0.15;
  const auto moved = episode::run_episode(Task::scrape, tool, bowl, o);
  INFO(moved.reason);
  CHECK(moved.success);
  CHECK(moved.base_advance == Approx(0.15));
  CHECK_FALSE(moved.out_of_reach);
  REQUIRE_FALSE(moved.warnings.empty());
  CHECK_THAT(moved.warnings.back(), Catch::Contains("the base drove 0.150 m closer") && Catch::Contains("out of the arm's reach"));
  // off the table's edge: refused, not dropped
  o.container_offset = {0.0, 0.78, 0};
  const auto off = episode::run_episode(Task::scrape, tool, bowl, o);
  CHECK_THAT(off.reason, Catch::Contains("does not stand on the table"));
}
