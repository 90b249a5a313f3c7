// Generated objects' names as the command line takes them: gen:KIND:INDEX and gen:KIND:A-B. A
// name that parses reads the same from its printed form; a range expands to names that parse.
#include "fuzz_support.hpp"
#include "tooluse/geometry/corpus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  tooluse::fuzz::expect_only_tooluse_errors([&] {
    if (const auto name = tooluse::parse_corpus_name(text)) {
      const auto again = tooluse::parse_corpus_name(name->str());
      tooluse::fuzz::require(again && again->kind == name->kind && again->index == name->index, "a parsed name reads the same from its printed form");
    }
  });
  for (const bool tools : {true, false}) {
    tooluse::fuzz::expect_only_tooluse_errors([&] {
      for (const std::string& name : tooluse::expand_corpus_names(text, tools ? tooluse::corpus_tool_kinds() : tooluse::corpus_container_kinds()))
        tooluse::fuzz::require(tooluse::parse_corpus_name(name).has_value(), "an expanded name parses");
    });
  }
  return 0;
}
