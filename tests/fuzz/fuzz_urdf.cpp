// parse_urdf (urdfdom, then the project's model) on arbitrary text; a model that builds gets a
// chain from its root to every link and forward kinematics at zero, which must stay finite.
#include "fuzz_support.hpp"
#include "tooluse/kinematics/chain.hpp"
#include "tooluse/kinematics/urdf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace k = tooluse::kinematics;
  tooluse::fuzz::expect_only_tooluse_errors([&] {
    const k::RobotModel robot = k::parse_urdf(std::string_view(reinterpret_cast<const char*>(data), size));
    const std::string& root = robot.links()[static_cast<std::size_t>(robot.root_link())].name;
    for (const k::Link& link : robot.links()) {
      const k::Chain chain = k::Chain::build(robot, root, link.name);
      k::ChainData<double> fk(chain);
      k::forward_kinematics(chain, Eigen::VectorXd::Zero(chain.dof()), fk);
      tooluse::fuzz::require(fk.tip.world_p.allFinite() && fk.tip.world_R.allFinite(), "forward kinematics of a built model is finite");
    }
  });
  return 0;
}
