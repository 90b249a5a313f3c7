// The tooluse program as a user runs it: files in, JSON out, clear errors and exit codes.
#include <catch2/catch.hpp>
#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tooluse/superquadric/sampling.hpp"

namespace sq = tooluse::superquadric;

namespace {
struct Run {
  int exit_code;
  std::string out;
};
Run run(const std::string& args) {
  const std::string command = std::string(TOOLUSE_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string out;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) out += buffer.data();
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}
}  // namespace

TEST_CASE("tooluse fit --json prints the fitted model", "[cli]") {
  const sq::Superellipsoid<double> box{Eigen::Vector3d(0.04, 0.02, 0.01), 0.3, 0.5};
  const tooluse::Points3 cloud = sq::sample_surface(box, 0.002);
  {
    std::ofstream out("cli_box.xyz");
    for (Eigen::Index i = 0; i < cloud.cols(); ++i) out << cloud(0, i) << ' ' << cloud(1, i) << ' ' << cloud(2, i) << '\n';
  }
  const Run r = run("fit cli_box.xyz --json --surface cli_box_surface.ply");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j.at("model") == "superellipsoid");
  std::vector<double> scale = j.at("scale");
  std::sort(scale.begin(), scale.end());
  CHECK(scale[0] == Approx(0.01).epsilon(0.05));
  CHECK(scale[2] == Approx(0.04).epsilon(0.05));
  CHECK(j.at("world_T_shape").size() == 16);
  for (const char* key : {"exponents", "taper", "bend", "rms_radial", "iterations", "time_ms"}) CHECK(j.contains(key));
  std::ifstream surface("cli_box_surface.ply");
  std::string first;
  std::getline(surface, first);
  CHECK(first == "ply");
  std::remove("cli_box.xyz");
  std::remove("cli_box_surface.ply");
}

TEST_CASE("tooluse fit fails clearly on bad input", "[cli][errors]") {
  const Run missing = run("fit does_not_exist.ply");
  CHECK(missing.exit_code == 1);
  CHECK(missing.out.find("does not exist") != std::string::npos);
  std::ofstream("cli_few.xyz") << "0 0 0\n1 0 0\n0 1 0\n";
  const Run few = run("fit cli_few.xyz");
  CHECK(few.exit_code == 1);
  CHECK(few.out.find("fewer than") != std::string::npos);
  std::remove("cli_few.xyz");
  const Run bad_model = run("fit x.xyz --model cube");
  CHECK(bad_model.exit_code != 0);
  CHECK(bad_model.out.find("cube") != std::string::npos);
}
