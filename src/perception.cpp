// tooluse::compiled: the perception pipeline (perceive_tool, perceive_container), compiled once.
#include "tooluse/perception/pipeline-inl.hpp"
