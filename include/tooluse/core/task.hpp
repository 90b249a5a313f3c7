#pragma once
// The tasks a tool is used for, shared by perception (which part acts, how to hold it) and skills.
#include <array>
#include <string>
#include <string_view>

#include "tooluse/core/error.hpp"

namespace tooluse {

enum class Task { scrape, scoop, cut };

inline constexpr std::array<Task, 3> kAllTasks{Task::scrape, Task::scoop, Task::cut};

constexpr std::string_view to_string(Task task) {
  switch (task) {
    case Task::scrape: return "scrape";
    case Task::scoop: return "scoop";
    case Task::cut: return "cut";
  }
  return "unknown";
}

inline Task parse_task(std::string_view name) {
  for (Task t : kAllTasks)
    if (to_string(t) == name) return t;
  throw Error("unknown task '" + std::string(name) + "' (use scrape, scoop or cut)");
}

}  // namespace tooluse
