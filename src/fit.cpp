// tooluse::compiled: the superquadric fit (fit), compiled once.
#include "tooluse/superquadric/fit-inl.hpp"
