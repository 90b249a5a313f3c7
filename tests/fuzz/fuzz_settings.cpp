// The settings parser as --set takes it (NAME=VALUE). An input whose first byte is even names a
// setting by its next two bytes (so that every setting is reached) and gives the value as text; any
// other input is read as lines of NAME=VALUE. Whatever is accepted leaves every option within its
// stated range.
#include <sstream>

#include "fuzz_support.hpp"
#include "tooluse/episode/settings.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ep = tooluse::episode;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> assignments;
  if (size >= 3 && data[0] % 2 == 0) {
    const auto& settings = ep::episode_settings();
    const std::size_t index = (data[1] + 256u * data[2]) % settings.size();
    assignments.push_back(settings[index].name + "=" + text.substr(3));
  } else {
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) assignments.push_back(line);
  }
  ep::EpisodeOptions options;
  for (const std::string& assignment : assignments)
    tooluse::fuzz::expect_only_tooluse_errors([&] { ep::set_episode_option(options, assignment); });
  bool in_range = true;
  try {
    ep::check_episode_options(options);
  } catch (const tooluse::Error&) {
    in_range = false;
  }
  tooluse::fuzz::require(in_range, "the options stay within their ranges after accepted settings");
  return 0;
}
