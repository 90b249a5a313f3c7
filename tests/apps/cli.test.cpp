// The tooluse program as a user runs it: files in, JSON out, clear errors and exit codes.
#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "tooluse/geometry/corpus.hpp"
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
  // The other outlier model fits the same clean box to the same size.
  const Run clutter = run("fit cli_box.xyz --json --outliers clutter");
  REQUIRE(clutter.exit_code == 0);
  std::vector<double> clutter_scale = nlohmann::json::parse(clutter.out).at("scale");
  std::sort(clutter_scale.begin(), clutter_scale.end());
  CHECK(clutter_scale[2] == Approx(0.04).epsilon(0.05));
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
  const Run bad_outliers = run("fit x.xyz --outliers everywhere");
  CHECK(bad_outliers.exit_code != 0);
  CHECK(bad_outliers.out.find("everywhere") != std::string::npos);
}

TEST_CASE("tooluse answers a malformed cloud file with one error line and nothing else", "[cli][errors]") {
  // Each once crashed or printed a dependency's messages first (PCL's readers).
  std::ofstream("cli_garbage.pcd") << "garbage\n";
  std::ofstream("cli_garbage.ply") << "ply\nformat ascii 1.0\nelement vertex 100000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  std::ofstream("cli_empty.pcd");
  for (const char* file : {"cli_garbage.pcd", "cli_garbage.ply", "cli_empty.pcd"}) {
    for (const std::string command : {"fit ", "features tool ", "features container "}) {
      const Run r = run(command + file);
      INFO(command << file << ": " << r.out);
      CHECK(r.exit_code == 1);
      CHECK(r.out.rfind("error: ", 0) == 0);
      CHECK(r.out.find(file) != std::string::npos);
      CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 1);
    }
    std::remove(file);
  }
}

TEST_CASE("seeds and counts on the command line are range-checked", "[cli][errors]") {
  for (const char* args : {"run --seed -1", "run --seed 99999999999999999999", "fit x.xyz --seed -1", "trials --task scrape --tools kitchen --seeds 0",
                           "trials --task scrape --tools kitchen --seeds -3", "eval-perception --jobs 0"}) {
    const Run r = run(args);
    INFO(args << ": " << r.out);
    CHECK(r.exit_code != 0);
    CHECK(r.out.find("--seed") + r.out.find("--jobs") != 2 * std::string::npos);
    CHECK(r.out.find("a whole number from") != std::string::npos);
  }
  const Run shard = run("trials --task scrape --tools kitchen --shard 1/2x --out cli_shard.jsonl");
  CHECK(shard.exit_code == 1);
  CHECK(shard.out.find("--shard takes I/N") != std::string::npos);
}

TEST_CASE("tooluse features tool prints the features a skill needs", "[cli][perception]") {
  const Run r = run("features tool kitchen:chef_knife --task cut --json --picture cli_knife.png");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  for (const char* key : {"grasp_point", "grasp_frame", "tip", "heel", "action_centre", "blade_point", "blade_direction",
                          "major_axis", "action_part", "tool_T_task"})
    CHECK(j.contains(key));
  CHECK(j.at("usable") == true);
  CHECK(j.at("tool_T_task").at("value").size() == 16);
  // The procedural chef's knife lies along +x from its butt at 0 to its tip at 0.32 m.
  const std::vector<double> tip = j.at("tip").at("value");
  CHECK(tip[0] == Approx(0.32).margin(0.012));
  std::ifstream png("cli_knife.png", std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  CHECK(std::string(magic + 1, 3) == "PNG");
  std::remove("cli_knife.png");
  const Run spoon = run("features tool kitchen:spoon --task cut");
  CHECK(spoon.exit_code == 0);
  CHECK(spoon.out.find("not usable") != std::string::npos);
}

TEST_CASE("tooluse features container gives the rim and the edge point nearest a query", "[cli][perception]") {
  const Run r = run("features container kitchen:bowl --complete --query 0.5 0 0.06 --json");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  CHECK(j.at("rim_radius").get<double>() == Approx(0.082).margin(0.003));
  CHECK(j.at("depth").get<double>() == Approx(0.06).margin(0.003));
  const std::vector<double> edge = j.at("edge_point");
  CHECK(edge[0] == Approx(0.082).margin(0.003));
  CHECK(std::abs(edge[1]) < 0.003);
  for (const char* key : {"opening_axis", "rim_centre", "rim"}) CHECK(j.contains(key));
}

TEST_CASE("tooluse features fails clearly on bad input", "[cli][perception][errors]") {
  const Run unknown = run("features tool kitchen:spork --task scoop");
  CHECK(unknown.exit_code == 1);
  CHECK(unknown.out.find("unknown procedural tool 'spork'") != std::string::npos);
  const Run bad_task = run("features tool kitchen:spoon --task stir");
  CHECK(bad_task.exit_code != 0);
  CHECK(bad_task.out.find("stir") != std::string::npos);
  std::ofstream flat("cli_flat.xyz");
  for (int i = 0; i < 40; ++i)
    for (int k = 0; k < 40; ++k) flat << i * 0.005 << ' ' << k * 0.005 << " 0\n";
  flat.close();
  const Run plate = run("features container cli_flat.xyz");
  CHECK(plate.exit_code == 1);
  CHECK(plate.out.find("holds nothing") != std::string::npos);
  std::remove("cli_flat.xyz");
}

TEST_CASE("tooluse run, trials and report explain bad input", "[cli][skills]") {
  SECTION("a tool that is neither a file nor a bundled name") {
    const Run r = run("run --task cut --tool no_such_knife.stl");
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.out, Catch::Contains("neither a file nor a bundled tool") && Catch::Contains("chef_knife"));
  }
  SECTION("a replay file that is not a trajectory") {
    std::ofstream("cli_bad_trajectory.csv") << "time,a\n0,zero\n";
    const Run r = run("run --task cut --replay cli_bad_trajectory.csv");
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.out, Catch::Contains("line 2: 'zero' in column 'a' is not a finite number"));
  }
  SECTION("a shard that does not exist") {
    const Run r = run("trials --task cut --tools chef_knife --shard 2/2");
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.out, Catch::Contains("--shard takes I/N, whole numbers with 0 <= I < N"));
  }
  SECTION("a folder without meshes") {
    std::filesystem::create_directories("cli_empty_folder");
    const Run r = run("trials --task scrape --tools cli_empty_folder --containers bowl");
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.out, Catch::Contains("holds no mesh files"));
  }
  SECTION("results that are not JSON lines") {
    std::ofstream("cli_bad_results.jsonl") << "{\"task\":\"cut\",\"tool\":\"a\",\"container\":\"block\",\"success\":true}\nnot json\n";
    const Run r = run("report cli_bad_results.jsonl");
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.out, Catch::Contains("line 2 is not JSON"));
  }
}

TEST_CASE("tooluse settings lists the options --set changes, and --set reaches the skill", "[cli][skills]") {
  const Run list = run("settings --task scoop");
  REQUIRE(list.exit_code == 0);
  CHECK_THAT(list.out, Catch::Contains("scoop.sweep") && Catch::Contains("0.05") && Catch::Contains("grains.radius"));
  CHECK_THAT(list.out, !Catch::Contains("cut.pull_length"));
  CHECK_THAT(list.out, Catch::Contains("perception.min_task_score"));  // perception's options are shared
  const Run markdown = run("settings --markdown");
  REQUIRE(markdown.exit_code == 0);
  CHECK_THAT(markdown.out, Catch::Contains("| `scoop.sweep` | 0.05 | m | 0 to 1 |") && Catch::Contains("| `cut.pull_length` |"));
  SECTION("refused before anything runs") {
    for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
             {"--set no.such=1", "no setting 'no.such'"},
             {"--set scoop.sweep=abc", "'abc' is not a number"},
             {"--set grains.count=2.5", "takes a whole number"},
             {"--set scoop.sweep=-1", "outside"},
             {"--set scoop.sweep", "NAME=VALUE"}}) {
      const Run r = run("run --task scoop " + args);
      INFO(args << "\n" << r.out);
      CHECK(r.exit_code == 1);
      CHECK_THAT(r.out, Catch::Contains(message));
    }
  }
  SECTION("a setting changes the episode and is recorded with its result") {
    // the scoop refuses the bundled bowl once it must go 0.5 m into the material
    const Run r = run("run --task scoop --set scoop.min_depth=0.5 --json");
    INFO(r.out);
    CHECK(r.exit_code == 3);
    const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
    CHECK(j["settings"]["scoop.min_depth"].get<double>() == 0.5);
    CHECK_THAT(j["reason"].get<std::string>(), Catch::Contains("too shallow") && Catch::Contains("0.5"));
  }
}

TEST_CASE("tooluse report counts successes per tool and container", "[cli][skills]") {
  // hand-written results: the table must add them up exactly
  {
    std::ofstream out("cli_results.jsonl");
    out << R"({"task":"scrape","tool":"spatula","container":"bowl","success":true})" << '\n'
        << R"({"task":"scrape","tool":"spatula","container":"bowl","success":false})" << '\n'
        << R"({"task":"scrape","tool":"spatula","container":"mug","success":true})" << '\n'
        << R"({"task":"scrape","tool":"knife","container":"bowl","success":false})" << '\n';
  }
  const Run r = run("report cli_results.jsonl --picture cli_results_map.png");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("| tool | bowl | mug | all |"));
  CHECK_THAT(r.out, Catch::Contains("| spatula | 1/2 | 1/1 | 2/3 |"));
  CHECK_THAT(r.out, Catch::Contains("| knife | 0/1 | - | 0/1 |"));
  CHECK_THAT(r.out, Catch::Contains("2 of 4 trials succeeded (50 %)"));
  CHECK_THAT(r.out, !Catch::Contains("did not succeed"));
  const Run reasons = run("report cli_results.jsonl --reasons --picture cli_results_map.png");
  CHECK_THAT(reasons.out, Catch::Contains("Trials that did not succeed:") && Catch::Contains("- spatula / bowl: no reason given") &&
                              Catch::Contains("- knife / bowl: no reason given"));
  std::ifstream png("cli_results_map.png", std::ios::binary);
  char sig[4] = {};
  png.read(sig, 4);
  CHECK(std::string(sig + 1, 3) == "PNG");
}

TEST_CASE("tooluse --version names the commit it was built from", "[cli]") {
  const Run r = run("--version");
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::StartsWith("tooluse "));
  // the checkout's HEAD, when the sources are a git checkout and git is there
  FILE* pipe = popen(("git -C \"" + std::string(TOOLUSE_SOURCE_DIR) + "\" rev-parse --short HEAD 2>/dev/null").c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::array<char, 128> head{};
  const bool got = std::fgets(head.data(), head.size(), pipe) != nullptr;
  if (pclose(pipe) == 0 && got) {
    std::string commit(head.data());
    commit.erase(commit.find_last_not_of("\n") + 1);
    CHECK_THAT(r.out, Catch::Contains("(" + commit));
  } else {
    CHECK_THAT(r.out, Catch::Contains("(unknown)"));
  }
}

TEST_CASE("tooluse trials --resume runs only the trials its file lacks", "[cli][skills]") {
  // a spatula has no blade: each cut trial is a quick refusal
  const std::string file = "cli_resume.jsonl";
  std::remove(file.c_str());
  REQUIRE(run("trials --task cut --tools spatula_flat --out " + file).exit_code == 0);
  auto lines = [&] {
    std::vector<std::string> out;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  };
  const std::vector<std::string> first = lines();
  REQUIRE(first.size() == 1);
  SECTION("the missing seeds are added, the kept line is untouched") {
    const Run r = run("trials --task cut --tools spatula_flat --seeds 3 --resume --out " + file);
    INFO(r.out);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains("1 trials already in " + file + ", 2 to run"));
    const auto now = lines();
    REQUIRE(now.size() == 3);
    CHECK(now[0] == first[0]);
    std::vector<int> seeds;
    for (const auto& line : now) seeds.push_back(nlohmann::json::parse(line).at("seed").get<int>());
    CHECK(seeds == std::vector<int>{0, 1, 2});
  }
  SECTION("a last line cut short is run again") {
    std::ofstream(file, std::ios::app) << R"({"task":"cut","tool":"spa)";
    const Run r = run("trials --task cut --tools spatula_flat --seeds 2 --resume --out " + file);
    INFO(r.out);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains("line 2 is cut short"));
    const auto now = lines();
    REQUIRE(now.size() == 2);
    CHECK(nlohmann::json::parse(now[1]).at("seed").get<int>() == 1);
  }
  SECTION("a file of another sweep is refused") {
    const Run other = run("trials --task scrape --tools spatula_flat --containers bowl --resume --out " + file);
    CHECK(other.exit_code == 1);
    CHECK_THAT(other.out, Catch::Contains("line 1 is a trial of 'cut', not of 'scrape'"));
    const Run settings = run("trials --task cut --tools spatula_flat --set cut.pull_length=0.1 --resume --out " + file);
    CHECK(settings.exit_code == 1);
    CHECK_THAT(settings.out, Catch::Contains("line 1 was run with other settings"));
    const Run no_file = run("trials --task cut --tools spatula_flat --resume");
    CHECK(no_file.exit_code == 1);
    CHECK_THAT(no_file.out, Catch::Contains("--resume needs --out"));
    CHECK(lines() == first);
  }
  std::remove(file.c_str());
}

TEST_CASE("tooluse report shows outcomes per seed, pairs that differ between seeds, and the truth's verdict", "[cli][skills]") {
  // a blade and a spatula cutting, two seeds each; the generator's truth says only the blade can cut
  const std::string phase = R"([{"name":"cut","start":0,"end":1,"reason":"timeout","reached":false,"final_distance":0.02,"ticks":100,"arm_contact_s":0}])";
  {
    std::ofstream out("cli_seeds.jsonl");
    out << R"({"task":"cut","tool":"gen:chef_knife:0","tool_source":"gen:chef_knife:0","container":"block","seed":0,"success":true,"phases":)" << phase << "}\n"
        << R"({"task":"cut","tool":"gen:chef_knife:0","tool_source":"gen:chef_knife:0","container":"block","seed":1,"success":false,"reason":"glue left","phases":)" << phase << "}\n"
        << R"({"task":"cut","tool":"gen:spatula:0","tool_source":"gen:spatula:0","container":"block","seed":0,"success":false,"reason":"no blade"})" << '\n'
        << R"({"task":"cut","tool":"gen:spatula:0","tool_source":"gen:spatula:0","container":"block","seed":1,"success":false,"reason":"no blade"})" << '\n';
  }
  const Run r = run("report cli_seeds.jsonl --reasons --picture cli_seeds_map.png");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("seed 0 1/2; seed 1 0/2;"));
  CHECK_THAT(r.out, Catch::Contains("pairs whose outcome differs between seeds: 1 of 2"));
  CHECK_THAT(r.out, Catch::Contains("- gen:chef_knife:0 / block: seed 0 succeeded; seed 1 failed (glue left);"));
  CHECK_THAT(r.out, Catch::Contains("where the task is possible, 1 of 2 succeeded (50.0 %; 0 refused before the skill ran)"));
  CHECK_THAT(r.out, Catch::Contains("where it is not, 2 of 2 did not succeed (2 refused)"));
}

TEST_CASE("tooluse corpus writes generated objects, clean and as scanned, with their truth", "[cli][corpus]") {
  std::filesystem::remove_all("cli_corpus");
  const Run r = run("corpus --tools gen:spatula:0 --containers gen:bowl:3-4 --out cli_corpus");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("wrote 3 objects"));
  for (const std::string stem : {"gen_spatula_0", "gen_bowl_3", "gen_bowl_4"})
    for (const std::string ext : {".ply", ".scan.ply", ".json"}) CHECK(std::filesystem::exists("cli_corpus/" + stem + ext));
  // the files hold the generator's own mesh and truth
  const tooluse::GeneratedContainer bowl = tooluse::corpus_container(*tooluse::parse_corpus_name("gen:bowl:3"));
  std::ifstream json_file("cli_corpus/gen_bowl_3.json");
  const auto j = nlohmann::json::parse(json_file);
  CHECK(j["truth"]["depth"].get<double>() == bowl.shape.truth.depth);
  CHECK(j["truth"]["rim_radius"].get<double>() == bowl.shape.truth.rim_radius);
  std::ifstream ply("cli_corpus/gen_bowl_3.ply");
  std::string line, vertices;
  while (std::getline(ply, line) && line != "end_header")
    if (line.rfind("element vertex ", 0) == 0) vertices = line.substr(15);
  CHECK(vertices == std::to_string(bowl.shape.object.mesh().vertices.cols()));
  const Run bad = run("corpus --containers bowl --out cli_corpus");
  CHECK(bad.exit_code == 1);
  CHECK_THAT(bad.out, Catch::Contains("'bowl' is not a generated object"));
}

TEST_CASE("tooluse eval-perception --tools judges generated and bundled tools against their truth", "[cli][perception][corpus]") {
  std::filesystem::remove("cli_tools.jsonl");
  const Run r = run("eval-perception --tools gen:chef_knife:1,gen:spatula:0,gen:fork:2,table_knife --seeds 2 --jobs 2 --out cli_tools.jsonl");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  for (const std::string row : {"| chef_knife | 2 |", "| spatula | 2 |", "| fork | 2 |", "| bundled | 2 |", "| all | 8 |"}) CHECK_THAT(r.out, Catch::Contains(row));
  CHECK_THAT(r.out, Catch::Contains("| task | fit, usable | fit, refused | unfit, refused | unfit, usable |"));
  std::ifstream file("cli_tools.jsonl");
  int lines = 0;
  for (std::string line; std::getline(file, line); ++lines) {
    const auto j = nlohmann::json::parse(line);
    INFO(line);
    REQUIRE(j["perceived"].get<bool>());
    const std::string name = j["tool"];
    const auto gen = tooluse::parse_corpus_name(name);
    if (!gen) continue;
    // "fit" is the generator's truth, not perception's verdict
    const tooluse::ToolTruth truth = tooluse::corpus_tool(*gen).shape.truth;
    CHECK(j["scrape"]["fit"].get<bool>() == truth.scrape);
    CHECK(j["scoop"]["fit"].get<bool>() == truth.scoop);
    CHECK(j["cut"]["fit"].get<bool>() == truth.cut);
    CHECK(j["rand_index"].get<double>() <= 1.0);
    if (j["cut"]["usable"].get<bool>()) CHECK(j["cut"]["tip_error"].get<double>() >= 0.0);
    else CHECK_THAT(j["cut"]["reason"].get<std::string>(), Catch::Contains("cut"));
  }
  CHECK(lines == 8);
  const Run bad = run("eval-perception --tools whisk");
  CHECK(bad.exit_code == 1);
  CHECK_THAT(bad.out, Catch::Contains("'whisk' has no known truth"));
}
