// ros2msg schemas derived from idl/: field types, nested definitions, constants, escapes.
#include <gtest/gtest.h>

#include "peral/recording/ros2msg.hpp"

using peral::recording::builtin_ros2msg_catalog;
using peral::recording::Ros2MsgCatalog;

TEST(Ros2Msg, PointCloud2LikeRos) {
  auto s = builtin_ros2msg_catalog().schema("sensor_msgs/msg/PointCloud2");
  EXPECT_EQ(
      s.rfind(
          "std_msgs/Header header\nuint32 height\nuint32 width\nsensor_msgs/PointField[] fields\n"
          "bool is_bigendian\nuint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n",
          0),
      0u)
      << s;
  EXPECT_NE(s.find("\n============================================================================="
                   "===\nMSG: std_msgs/Header\n"
                   "builtin_interfaces/Time stamp\nstring frame_id\n"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"), std::string::npos);
  EXPECT_NE(s.find("MSG: sensor_msgs/PointField\nuint8 INT8=1\n"), std::string::npos) << s;
}

TEST(Ros2Msg, EscapesArraysAndOwnConstants) {
  auto& c = builtin_ros2msg_catalog();
  EXPECT_NE(c.definition("geometry_msgs/msg/PoseWithCovariance")
                .find("geometry_msgs/Pose pose\nfloat64[36] covariance\n"),
            std::string::npos);
  EXPECT_NE(c.definition("peral/msg/Diagnostics").find("string component\n"), std::string::npos);
  EXPECT_NE(c.definition("peral/msg/WheelCommand").find("uint8 MODE_MANUAL=3\n"),
            std::string::npos);
  EXPECT_EQ(c.schema("nope/msg/Nothing"), "");
}

TEST(Ros2Msg, BadIdlIsReportedNotCrashed) {
  Ros2MsgCatalog c;
  std::string err;
  EXPECT_FALSE(c.add_idl("x.idl", "module a { struct B { double x }; };", &err));
  EXPECT_NE(err.find("x.idl"), std::string::npos);
  EXPECT_FALSE(c.add_idl("y.idl", "module a { interface I {}; };", &err));
  EXPECT_FALSE(c.add_idl("z.idl", "module a {", &err));
  const std::string junk = "}{;::<>[]=";
  for (std::size_t n = 0; n < junk.size(); ++n) c.add_idl("j.idl", junk.substr(n), &err);
}
