#include "tooluse/kinematics/urdf.hpp"

#include "tooluse/kinematics/chain.hpp"

#include <catch2/catch.hpp>

namespace kin = tooluse::kinematics;
using Catch::Contains;

namespace {
std::string robot(const std::string& body) { return "<robot name=\"r\">" + body + "</robot>"; }
const std::string two_links = R"(<link name="a"/><link name="b"/>)";
std::string joint(const std::string& type, const std::string& extra = "", const std::string& parent = "a",
                  const std::string& child = "b") {
  return "<joint name=\"j\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/>" + extra + "</joint>";
}
const std::string limit = R"(<limit lower="-1" upper="1" effort="1" velocity="1"/>)";
}  // namespace

TEST_CASE("a small URDF parses into links, joints and limits", "[kinematics][urdf]") {
  const auto m = kin::parse_urdf(robot(two_links + joint("revolute", "<axis xyz=\"0 0 2\"/>" + limit +
                                                                         "<origin xyz=\"1 2 3\" rpy=\"0 0 1.5707963267948966\"/>")));
  REQUIRE(m.joints().size() == 1);
  const auto& j = m.joint("j");
  CHECK(j.type == kin::JointType::revolute);
  CHECK(j.axis.isApprox(Eigen::Vector3d::UnitZ()));  // normalised
  CHECK(j.parent_T_joint.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  CHECK((j.parent_T_joint.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  CHECK(j.limits.lower == -1);
  CHECK(j.limits.soft_upper == 1);  // no safety controller: the hard limits
  CHECK(m.links()[m.root_link()].name == "a");
  CHECK_FALSE(m.link("b").inertial.has_value());  // a link without inertia is fine
}

TEST_CASE("URDF errors name the problem", "[kinematics][urdf]") {
  CHECK_THROWS_WITH(kin::parse_urdf(""), Contains("not a valid URDF"));
  CHECK_THROWS_WITH(kin::parse_urdf("<robot"), Contains("not a valid URDF"));
  CHECK_THROWS_WITH(kin::parse_urdf(robot(two_links + joint("fixed", "", "a", "nowhere"))), Contains("nowhere"));
  CHECK_THROWS_WITH(kin::parse_urdf(robot(two_links + joint("banana"))), Contains("banana"));
  CHECK_THROWS_WITH(kin::parse_urdf(robot(two_links + joint("floating"))), Contains("does not support"));
  CHECK_THROWS_WITH(kin::parse_urdf(robot(two_links + joint("revolute", "<axis xyz=\"0 0 1\"/>"))),
                    Contains("does not specify limits"));
  CHECK_THROWS_WITH(kin::parse_urdf(robot(two_links + joint("revolute", "<axis xyz=\"0 0 0\"/>" + limit))),
                    Contains("zero or non-finite axis"));
  CHECK_THROWS_WITH(kin::parse_urdf(robot(two_links + joint("revolute", R"(<limit lower="1" upper="-1" effort="1" velocity="1"/>)"))),
                    Contains("above upper limit"));
  CHECK_THROWS_WITH(kin::parse_urdf(robot(two_links + joint("fixed", "<origin xyz=\"1 abc 3\"/>"))),
                    Contains("not a valid URDF"));
  CHECK_THROWS_WITH(kin::parse_urdf(robot(two_links + joint("revolute", limit + "<mimic joint=\"ghost\"/>"))),
                    Contains("ghost"));
  // two roots, and a cycle
  CHECK_THROWS_WITH(kin::parse_urdf(robot(two_links + "<link name=\"c\"/>" + joint("fixed"))), Contains("not a valid URDF"));
  CHECK_THROWS_WITH(kin::parse_urdf(robot(two_links + joint("fixed") +
                                          "<joint name=\"k\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>")),
                    Contains("not a valid URDF"));
  CHECK_THROWS_WITH(kin::load_urdf("/nonexistent/robot.urdf"), Contains("/nonexistent/robot.urdf"));
}

TEST_CASE("a '%' outside comments is refused before the URDF parser prints it as a format", "[kinematics][urdf][errors]") {
  // urdfdom 3.0 hands unparsable text to printf as the format: "%n" there wrote through a garbage pointer
  CHECK_THROWS_WITH(kin::parse_urdf(robot(two_links + joint("revo%nlute"))), Contains("'%' outside a comment"));
  CHECK_NOTHROW(kin::parse_urdf("<!-- 100% made for the test -->" + robot(two_links + joint("fixed"))));
}

TEST_CASE("URDF text that is not UTF-8 is refused before the XML parser reads past it", "[kinematics][urdf][errors]") {
  // TinyXML 2.6 read past its buffer on a broken multi-byte character in a name
  CHECK_THROWS_WITH(kin::parse_urdf("<?xml><or\xee\xff igk=\"\x80\""), Contains("not valid UTF-8 at byte 10"));
  CHECK_NOTHROW(kin::parse_urdf(robot(R"(<link name="a"><!-- größer, 大きい --></link><link name="b"/>)" + joint("fixed"))));
}

TEST_CASE("RobotModel::build checks trees made in code", "[kinematics][urdf]") {
  std::vector<kin::Link> links(3);
  links[0].name = "a";
  links[1].name = "b";
  links[2].name = "c";
  kin::Joint ab;
  ab.name = "ab";
  ab.parent_link = 0;
  ab.child_link = 1;
  kin::Joint bc = ab;
  bc.name = "bc";
  bc.parent_link = 1;
  bc.child_link = 2;
  kin::Joint ca = ab;
  ca.name = "ca";
  ca.parent_link = 2;
  ca.child_link = 0;
  CHECK_NOTHROW(kin::RobotModel::build("ok", links, {ab, bc}));
  CHECK_THROWS_WITH(kin::RobotModel::build("loop", links, {ab, bc, ca}), Contains("cycle"));
  kin::Joint twice = bc;
  twice.name = "again";
  twice.parent_link = 0;
  CHECK_THROWS_WITH(kin::RobotModel::build("two parents", links, {ab, bc, twice}), Contains("two parent joints"));
  kin::Joint nan_origin = bc;
  nan_origin.parent_T_joint.translation().x() = std::nan("");
  CHECK_THROWS_WITH(kin::RobotModel::build("nan", links, {ab, nan_origin}), Contains("non-finite origin"));
  const auto ok = kin::RobotModel::build("ok", links, {ab, bc});
  CHECK_THROWS_WITH(ok.link_index("zz"), Contains("no link named 'zz'"));
  CHECK_THROWS_WITH(kin::Chain::build(ok, "a", "zz"), Contains("zz"));
}
