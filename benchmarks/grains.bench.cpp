// One grain scene in two engines, step for step: N spheres (8 mm, 1 g, friction 0.4, the
// episodes' grains) dropped as a lattice into a 16-sided tub of boxes (30 cm across), settled
// for 1.5 s, then a spoon-sized box (6 x 4 x 1 cm) pushed back and forth through them at
// 0.1 m/s, its underside 2.5 cm above the floor (no grain squeezed under it). Timed: the steps
// of the push, at 2 ms (the world's default).
// Bullet (double precision, the project's World; with its own contact-breaking threshold and
// broadphase margin, 20 and 50 mm, with the scoop's, 5 and 2 mm, and with each alone) against
// MuJoCo 2.2.2 (pyramidal cones, sparse Jacobians; Newton, CG and PGS solvers). Counters:
// ms_per_step, and grains_in_tub at the end, which says that the engine kept the pile in the tub.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tooluse/sim/world.hpp"

namespace {
namespace sim = tooluse::sim;
using Eigen::Vector3d;

constexpr double grain_radius = 0.008, grain_mass = 0.001, friction = 0.4;
constexpr double tub_radius = 0.15, tub_height = 0.12, wall_half_thickness = 0.01, dt = 0.002;
constexpr int wall_count = 16;
const Vector3d spoon_half_size{0.03, 0.02, 0.005};
constexpr double settle_seconds = 1.5, push_speed = 0.1, push_reach = 0.08, push_height = 0.03;
constexpr double first_layer = 0.05;  ///< above the spoon, so that no grain starts inside it

/// Grain centres: a square lattice 2.1 radii apart within the tub, layer on layer from 5 cm up.
std::vector<Vector3d> lattice(int count) {
  const double pitch = 2.1 * grain_radius, reach = tub_radius - wall_half_thickness - 2 * grain_radius;
  std::vector<Vector3d> ring;
  const int n = static_cast<int>(reach / pitch);
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      if (std::hypot(i * pitch, j * pitch) <= reach) ring.emplace_back(i * pitch, j * pitch, 0);
  std::vector<Vector3d> out;
  for (int k = 0; k < count; ++k)
    out.push_back(ring[static_cast<std::size_t>(k) % ring.size()] + Vector3d(0, 0, first_layer + (k / static_cast<int>(ring.size())) * pitch));
  return out;
}
/// The wall boxes' centres and their yaw about z; the floor is one more box under z = 0.
struct Wall {
  Vector3d centre;
  double yaw;
};
std::vector<Wall> walls() {
  std::vector<Wall> out;
  for (int k = 0; k < wall_count; ++k) {
    const double a = 2 * std::numbers::pi * k / wall_count;
    out.push_back({Vector3d((tub_radius + wall_half_thickness) * std::cos(a), (tub_radius + wall_half_thickness) * std::sin(a), tub_height / 2), a});
  }
  return out;
}
double wall_half_width() { return (tub_radius + 2 * wall_half_thickness) * std::tan(std::numbers::pi / wall_count); }
/// The spoon's centre at time t of the push: along x, back and forth.
Vector3d spoon_at(double t) {
  const double period = 4 * push_reach / push_speed, phase = std::fmod(t, period) / period;
  const double x = phase < 0.5 ? -push_reach + 4 * push_reach * phase : 3 * push_reach - 4 * push_reach * phase;
  return {x, 0, push_height};
}
int count_in_tub(const std::vector<Vector3d>& centres) {
  int n = 0;
  for (const Vector3d& p : centres) n += p.head<2>().norm() < tub_radius && p.z() > 0 && p.z() < tub_height;
  return n;
}

void BM_GrainScene_Bullet(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  sim::WorldOptions options;
  options.table = false;
  options.physics_dt = dt;
  options.contact_breaking_threshold = 1e-3 * static_cast<double>(state.range(1));
  options.broadphase_margin = 1e-3 * static_cast<double>(state.range(2));
  state.SetLabel("contact-breaking threshold " + std::to_string(state.range(1)) + " mm, broadphase margin " +
                 std::to_string(state.range(2)) + " mm");
  sim::World world(options);
  Eigen::Isometry3d floor = Eigen::Isometry3d::Identity();
  floor.translation() = Vector3d(0, 0, -wall_half_thickness);
  world.add_box("floor", Vector3d(tub_radius + 2 * wall_half_thickness, tub_radius + 2 * wall_half_thickness, wall_half_thickness), 0, floor,
                {friction});
  for (const Wall& w : walls()) {
    Eigen::Isometry3d T(Eigen::AngleAxisd(w.yaw, Vector3d::UnitZ()));
    T.translation() = w.centre;
    world.add_box("wall", Vector3d(wall_half_thickness, wall_half_width(), tub_height / 2), 0, T, {friction});
  }
  std::vector<btRigidBody*> grains;
  for (const Vector3d& p : lattice(count)) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = p;
    grains.push_back(world.add_sphere("grain", grain_radius, grain_mass, T, {friction}));
  }
  Eigen::Isometry3d spoon_pose = Eigen::Isometry3d::Identity();
  spoon_pose.translation() = spoon_at(0);
  btRigidBody* spoon = world.add_box("spoon", spoon_half_size, 0, spoon_pose, {friction});
  spoon->setCollisionFlags(spoon->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  auto move_spoon = [&] {
    spoon_pose.translation() = spoon_at(world.time() + dt);
    spoon->setWorldTransform(sim::to_bt(spoon_pose));
  };
  while (world.time() < settle_seconds) move_spoon(), world.step();
  int steps = 0;
  for (auto _ : state) {
    move_spoon();
    world.step();
    ++steps;
  }
  std::vector<Vector3d> centres;
  for (const btRigidBody* g : grains) centres.push_back(sim::to_eigen(g->getWorldTransform().getOrigin()));
  state.counters["ms_per_step"] = benchmark::Counter(1e-3 * steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["grains_in_tub"] = count_in_tub(centres);
}

/// The same scene in MJCF: the tub's boxes in the world body, the spoon a mocap body, each grain
/// a free body with one sphere (condim 3: sliding friction only, as in Bullet).
std::string mjcf(int count, const char* solver) {
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco><compiler angle=\"radian\"/><option timestep=\"" << dt << "\" gravity=\"0 0 -9.81\" jacobian=\"sparse\" solver=\"" << solver << "\"/>"
    << "<size nconmax=\"" << 5 * count << "\" njmax=\"" << 16 * count << "\" nstack=\"" << 16L * count * 16L * count + 10000000L << "\"/><worldbody>";
  const double floor_half = tub_radius + 2 * wall_half_thickness;
  x << "<geom type=\"box\" size=\"" << floor_half << ' ' << floor_half << ' ' << wall_half_thickness << "\" pos=\"0 0 " << -wall_half_thickness
    << "\" friction=\"" << friction << " 0 0\"/>";
  for (const Wall& w : walls())
    x << "<geom type=\"box\" size=\"" << wall_half_thickness << ' ' << wall_half_width() << ' ' << tub_height / 2 << "\" pos=\"" << w.centre.x()
      << ' ' << w.centre.y() << ' ' << w.centre.z() << "\" euler=\"0 0 " << w.yaw << "\" friction=\"" << friction << " 0 0\"/>";
  const Vector3d s = spoon_at(0);
  x << "<body name=\"spoon\" mocap=\"true\" pos=\"" << s.x() << ' ' << s.y() << ' ' << s.z() << "\"><geom type=\"box\" size=\""
    << spoon_half_size.x() << ' ' << spoon_half_size.y() << ' ' << spoon_half_size.z() << "\" friction=\"" << friction << " 0 0\"/></body>";
  for (const Vector3d& p : lattice(count))
    x << "<body pos=\"" << p.x() << ' ' << p.y() << ' ' << p.z() << "\"><freejoint/><geom type=\"sphere\" size=\"" << grain_radius
      << "\" mass=\"" << grain_mass << "\" condim=\"3\" friction=\"" << friction << " 0 0\"/></body>";
  x << "</worldbody></mujoco>";
  return x.str();
}

void BM_GrainScene_MuJoCo(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  const char* solvers[] = {"Newton", "CG", "PGS"};
  const std::string xml = mjcf(count, solvers[state.range(1)]);
  state.SetLabel(solvers[state.range(1)]);
  auto vfs = std::make_unique<mjVFS>();  // megabytes of file names: not on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), "grains.xml", static_cast<int>(xml.size())) != 0) throw std::runtime_error("MuJoCo: no room in the VFS");
  const int file = mj_findFileVFS(vfs.get(), "grains.xml");
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[file]));
  char error[1000] = "";
  mjModel* model = mj_loadXML("grains.xml", vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (model == nullptr) {
    state.SkipWithError(error);
    return;
  }
  mjData* data = mj_makeData(model);
  auto move_spoon = [&] {
    const Vector3d s = spoon_at(data->time + dt);
    for (int i = 0; i < 3; ++i) data->mocap_pos[i] = s[i];
  };
  while (data->time < settle_seconds) move_spoon(), mj_step(model, data);
  int steps = 0;
  for (auto _ : state) {
    move_spoon();
    mj_step(model, data);
    ++steps;
  }
  std::vector<Vector3d> centres;
  for (int b = 0; b < model->nbody; ++b)
    if (model->body_jntnum[b] == 1) centres.emplace_back(data->xpos[3 * b], data->xpos[3 * b + 1], data->xpos[3 * b + 2]);
  state.counters["ms_per_step"] = benchmark::Counter(1e-3 * steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["grains_in_tub"] = count_in_tub(centres);
  mj_deleteData(data);
  mj_deleteModel(model);
}

BENCHMARK(BM_GrainScene_Bullet)->ArgsProduct({{100, 600}, {20, 5}, {50, 2}})->Unit(benchmark::kMillisecond)->MinTime(2.0);
// Newton, MuJoCo's default, factors a dense system the size of the constraints: at 600 grains
// (5 500 rows) its settling alone ran past 4 minutes (over 0.3 s a step), so it runs at 100 only
BENCHMARK(BM_GrainScene_MuJoCo)->Args({100, 0})->ArgsProduct({{100, 600}, {1, 2}})->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
