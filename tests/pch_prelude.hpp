#pragma once
// Last in the test binaries' precompiled headers: glog (through Ceres) defines CHECK, which the
// test files' own Catch include defines again.
#undef CHECK
