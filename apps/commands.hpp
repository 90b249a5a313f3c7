#pragma once
// The subcommands of the tooluse program that run episodes, kept in their own translation unit.
#include <cstdint>
#include <string>
#include <vector>

struct RunArguments {
  std::string task = "scrape", tool, container, tool_cloud, container_cloud, out_dir, replay;
  std::vector<std::string> settings;  ///< NAME=VALUE
  std::uint64_t seed = 0;
  bool json = false, pictures = true;
};
struct TrialsArguments {
  std::string task = "scrape", tools, containers, shard, out;
  std::vector<std::string> settings;  ///< NAME=VALUE
  int seeds = 1;
  bool resume = false;  ///< keep the trials already in `out` and run only the others
};
struct ReportArguments {
  std::vector<std::string> inputs;
  std::string picture;
  bool reasons = false;  ///< also list every trial that did not succeed, with its reason
};

struct PerceptionEvalArguments {
  std::string containers, tools, out;  ///< neither: containers gen:all:0-33
  std::vector<std::string> settings;  ///< NAME=VALUE
  int seeds = 3;
  int jobs = 1;
};

struct CorpusArguments {
  std::string tools, containers, out;
};

int run_perception_eval_command(const PerceptionEvalArguments& arguments);
int run_corpus_command(const CorpusArguments& arguments);
int run_episode_command(const RunArguments& arguments);
int run_trials_command(const TrialsArguments& arguments);
int run_report_command(const ReportArguments& arguments);
int run_settings_command(const std::string& task, bool markdown);
