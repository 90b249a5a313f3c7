// An episode record as `tooluse report` and `trials --resume` read it: JSON text, then
// EpisodeResult. A record that reads back writes out and reads back again to the same JSON.
#include <nlohmann/json.hpp>

#include "fuzz_support.hpp"
#include "tooluse/episode/json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ep = tooluse::episode;
  const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  tooluse::fuzz::expect_only_tooluse_errors([&] {
    const ep::EpisodeResult first = j.get<ep::EpisodeResult>();
    const nlohmann::json written = first;
    const ep::EpisodeResult second = written.get<ep::EpisodeResult>();
    tooluse::fuzz::require(nlohmann::json(second) == written, "a record read back writes the same JSON");
  });
  return 0;
}
