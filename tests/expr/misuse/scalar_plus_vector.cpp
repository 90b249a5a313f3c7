// Must not compile: adding a scalar to a 3-vector. The test checks that the compiler says why.
#include "tooluse/expr.hpp"
#include "tooluse/robots/pr2.hpp"
#include "tooluse/kinematics/urdf.hpp"

int main() {
  namespace ex = tooluse::expr;
  const auto robot = tooluse::kinematics::parse_urdf(tooluse::robots::pr2_urdf);
  const auto chain = tooluse::kinematics::Chain::build(robot, "base_link", "r_gripper_tool_frame");
  const auto tip = ex::world_p(chain, "r_gripper_tool_frame");
  const auto wrong = ex::norm(tip) + tip;
  return sizeof(wrong) > 0 ? 0 : 1;
}
