#pragma once
// The bundled tasks as EpisodeTask types: scrape butter off a tool into a container, scoop grains
// out of one, cut a block on the table. Each is also in its own header, so that what uses one
// task does not recompile when another changes.
#include "tooluse/episode/cut_task.hpp"
#include "tooluse/episode/scoop_task.hpp"
#include "tooluse/episode/scrape_task.hpp"
